#pragma once
// Private: shared state of a Participant, kept alive by its endpoints.
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <map>
#include <mutex>
#include <string>

namespace roadfleet::transport::detail {

struct ParticipantState {
  eprosima::fastdds::dds::DomainParticipant* participant = nullptr;
  eprosima::fastdds::dds::Publisher* publisher = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber = nullptr;
  std::string profile;
  int domain_id = 0;
  std::string security_role;  ///< empty when unsecured

  ~ParticipantState();

  /// Registers `type` (owned; dropped if a type of that name is registered already) and
  /// returns the topic `name`, created on first use. Throws TransportError.
  eprosima::fastdds::dds::Topic* acquire_topic(const std::string& name, eprosima::fastdds::dds::TopicDataType* type);
  /// Releases one use of a topic; deletes it after the last endpoint.
  void release_topic(eprosima::fastdds::dds::Topic* topic);

 private:
  struct TopicUse {
    eprosima::fastdds::dds::Topic* topic = nullptr;
    int uses = 0;
  };
  std::mutex mutex_;
  std::map<std::string, TopicUse> topics_;
};

}  // namespace roadfleet::transport::detail
