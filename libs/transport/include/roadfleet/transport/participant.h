#pragma once
// RAII DomainParticipant built from the XML profiles. Light header: Fast DDS types are
// only forward-declared, so including it does not pull the Fast DDS headers in.
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>

namespace eprosima::fastdds::dds {
class DomainParticipant;
class DomainParticipantListener;
}

namespace roadfleet::transport {

struct DdsConfig;
struct DdsSecurity;

/// A DDS entity could not be created (unknown profile, inconsistent QoS, bad XML, ...).
/// what() names the entity, topic and profile.
class TransportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace detail {
struct ParticipantState;
}

/// Owns one DomainParticipant plus one DDS Publisher and Subscriber, created from an XML
/// participant profile with the domain id given here (the profile's domain is ignored).
/// Types are registered when the first endpoint of a type is created.
///
/// Lifetime: Publisher<T>/Subscriber<T> share the participant state, so the participant
/// is deleted only after its last endpoint, whatever the destruction order in user code.
class Participant {
 public:
  /// Loads config.qos_file and creates the participant from config.participant_profile
  /// on config.domain_id; with config.security.enabled, secured as config.security.role
  /// (DDS Security properties added to the profile's QoS; config.h DdsSecurity).
  /// `listener` (optional, not owned, must outlive the participant) gets participant
  /// discovery and authentication callbacks from the start.
  explicit Participant(const DdsConfig& config,
                       eprosima::fastdds::dds::DomainParticipantListener* listener = nullptr);
  /// Unsecured, with explicit values; throws TransportError naming the file/profile on failure.
  Participant(const std::filesystem::path& qos_file, std::string_view participant_profile, int domain_id);
  /// Same, secured when `security` is not null (its role and files).
  Participant(const std::filesystem::path& qos_file, std::string_view participant_profile, int domain_id,
              const DdsSecurity* security, eprosima::fastdds::dds::DomainParticipantListener* listener);
  ~Participant();
  Participant(Participant&&) noexcept;
  Participant& operator=(Participant&&) noexcept;
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  int domain_id() const;
  const std::string& profile() const;
  /// The DDS Security role this participant authenticated as; empty when unsecured.
  const std::string& security_role() const;
  /// The underlying Fast DDS participant (for what this wrapper does not cover).
  eprosima::fastdds::dds::DomainParticipant* native() const;
  const std::shared_ptr<detail::ParticipantState>& state() const { return state_; }

 private:
  std::shared_ptr<detail::ParticipantState> state_;
};

/// Loads an XML profiles file into the Fast DDS factory (idempotent per path).
/// Throws TransportError naming the file when it is missing or malformed.
void load_profiles(const std::filesystem::path& qos_file);

/// Fast DDS delivers between endpoints of the same process without the transport
/// (intraprocess delivery, on by default). Tests and benchmarks switch it off so that
/// samples really cross UDP/SHM. Affects participants created afterwards.
void set_intraprocess_delivery(bool enabled);

}  // namespace roadfleet::transport
