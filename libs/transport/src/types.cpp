#include "roadfleet/transport/types.h"

#include "roadfleetPubSubTypes.h"

namespace roadfleet::transport::detail {

// No -typeobject in fastddsgen: nothing to switch off for Cyclone interop
// (with -typeobject, call auto_fill_type_information(false)/auto_fill_type_object(false)).
eprosima::fastdds::dds::TopicDataType* make_type(const fleet::Pass*) { return new fleet::PassPubSubType(); }
eprosima::fastdds::dds::TopicDataType* make_type(const fleet::PassAck*) { return new fleet::PassAckPubSubType(); }
eprosima::fastdds::dds::TopicDataType* make_type(const fleet::SectionProfile*) {
  return new fleet::SectionProfilePubSubType();
}
eprosima::fastdds::dds::TopicDataType* make_type(const fleet::VehicleCalibration*) {
  return new fleet::VehicleCalibrationPubSubType();
}
eprosima::fastdds::dds::TopicDataType* make_type(const fleet::Query*) { return new fleet::QueryPubSubType(); }
eprosima::fastdds::dds::TopicDataType* make_type(const fleet::QueryReply*) {
  return new fleet::QueryReplyPubSubType();
}
eprosima::fastdds::dds::TopicDataType* make_type(const fleet::Health*) { return new fleet::HealthPubSubType(); }

}  // namespace roadfleet::transport::detail
