#include "roadfleet/fleet_solver/pass_body.h"

#include <stdexcept>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>

namespace roadfleet::services {

namespace {
constexpr std::size_t kEncapsulationBytes = 4;
}  // namespace

std::string encode_pass_body(const fleet::Pass& complete) {
  // The publishing agent instance is not part of the pass's content (a restarted agent
  // resends the same pass).
  fleet::Pass p = complete;
  p.agent_id("");
  std::string out(kEncapsulationBytes + fleet::Pass::getCdrSerializedSize(p), '\0');
  eprosima::fastcdr::FastBuffer buffer(out.data(), out.size());
  eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
  cdr.serialize_encapsulation();
  p.serialize(cdr);
  out.resize(cdr.getSerializedDataLength());
  return out;
}

fleet::Pass decode_pass_body(std::string_view body) {
  // Fast CDR reads from a mutable buffer; a copy keeps the caller's view untouched.
  std::string bytes(body);
  eprosima::fastcdr::FastBuffer buffer(bytes.data(), bytes.size());
  eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
  fleet::Pass p;
  try {
    cdr.read_encapsulation();
    p.deserialize(cdr);
  } catch (const eprosima::fastcdr::exception::Exception& e) {
    throw std::runtime_error(std::string("stored pass body: ") + e.what());
  }
  return p;
}

}  // namespace roadfleet::services
