#pragma once
// Type-support factories for the fleet IDL types. Declared with forward declarations so
// that endpoint headers stay light; defined in types.cpp over the fastddsgen PubSubTypes.
namespace eprosima::fastdds::dds {
class TopicDataType;
}
namespace fleet {
class Pass;
class PassAck;
class SectionProfile;
class VehicleCalibration;
class Query;
class QueryReply;
class Health;
}  // namespace fleet

namespace roadfleet::transport::detail {

// Each returns a new (caller-owned) TopicDataType; the tag pointer selects the type.
eprosima::fastdds::dds::TopicDataType* make_type(const fleet::Pass*);
eprosima::fastdds::dds::TopicDataType* make_type(const fleet::PassAck*);
eprosima::fastdds::dds::TopicDataType* make_type(const fleet::SectionProfile*);
eprosima::fastdds::dds::TopicDataType* make_type(const fleet::VehicleCalibration*);
eprosima::fastdds::dds::TopicDataType* make_type(const fleet::Query*);
eprosima::fastdds::dds::TopicDataType* make_type(const fleet::QueryReply*);
eprosima::fastdds::dds::TopicDataType* make_type(const fleet::Health*);

}  // namespace roadfleet::transport::detail
