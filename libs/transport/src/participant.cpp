#include "roadfleet/transport/participant.h"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/log/StdoutErrConsumer.hpp>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <spdlog/spdlog.h>

#include <memory>
#include <mutex>
#include <set>

#include "network_qos.h"
#include "participant_state.h"
#include "roadfleet/transport/config.h"

namespace fdds = eprosima::fastdds::dds;  // not "dds": Fast DDS 2.9 declares a global ::dds
using eprosima::fastrtps::types::ReturnCode_t;

namespace roadfleet::transport {

namespace {

// Fast DDS's own log goes to stdout by default (StdoutConsumer), where it interleaves with
// a program's output: a secured `fleetctl sections --json` printed a SECURITY error after
// its JSON at shutdown and the reader failed on it (CI, security.secured_services_and_roles).
// Its warnings and errors go to stderr instead, with the programs' own logs.
void fast_dds_log_to_stderr() {
  static std::once_flag once;
  std::call_once(once, [] {
    fdds::Log::ClearConsumers();
    fdds::Log::RegisterConsumer(std::make_unique<fdds::StdoutErrConsumer>());
  });
}

}  // namespace

void load_profiles(const std::filesystem::path& qos_file) {
  fast_dds_log_to_stderr();
  static std::mutex mutex;
  static std::set<std::string> loaded;
  std::lock_guard lock(mutex);
  const std::string path = std::filesystem::absolute(qos_file).lexically_normal().string();
  if (loaded.count(path)) return;
  if (!std::filesystem::is_regular_file(path)) throw TransportError("DDS QoS profiles file not found: " + path);
  if (fdds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(path) != ReturnCode_t::RETCODE_OK)
    throw TransportError("DDS QoS profiles file could not be parsed (see Fast DDS log): " + path);
  loaded.insert(path);
}

void set_intraprocess_delivery(bool enabled) {
  eprosima::fastrtps::LibrarySettingsAttributes att;
  att.intraprocess_delivery =
      enabled ? eprosima::fastrtps::INTRAPROCESS_FULL : eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(att);
}

namespace detail {

ParticipantState::~ParticipantState() {
  if (!participant) return;
  participant->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant);
}

fdds::Topic* ParticipantState::acquire_topic(const std::string& name, fdds::TopicDataType* type) {
  fdds::TypeSupport ts(type);  // owns type from here on
  const std::string type_name = ts.get_type_name();
  std::lock_guard lock(mutex_);
  if (participant->find_type(type_name).empty()) {
    if (ts.register_type(participant) != ReturnCode_t::RETCODE_OK)
      throw TransportError("DDS: cannot register type " + type_name);
  }
  auto& use = topics_[name];
  if (!use.topic) {
    use.topic = participant->create_topic(name, type_name, fdds::TOPIC_QOS_DEFAULT);
    if (!use.topic) {
      topics_.erase(name);
      throw TransportError("DDS: cannot create topic '" + name + "' of type " + type_name);
    }
  } else if (use.topic->get_type_name() != type_name) {
    throw TransportError("DDS: topic '" + name + "' already used with type " + use.topic->get_type_name() +
                         ", not " + type_name);
  }
  ++use.uses;
  return use.topic;
}

void ParticipantState::release_topic(fdds::Topic* topic) {
  std::lock_guard lock(mutex_);
  for (auto it = topics_.begin(); it != topics_.end(); ++it) {
    if (it->second.topic != topic) continue;
    if (--it->second.uses == 0) {
      participant->delete_topic(topic);
      topics_.erase(it);
    }
    return;
  }
}

}  // namespace detail

namespace {

std::shared_ptr<detail::ParticipantState> make_participant(const std::filesystem::path& qos_file,
                                                           std::string_view participant_profile, int domain_id,
                                                           const DdsSecurity* security, const DdsNetwork* network,
                                                           const std::string& role,
                                                           fdds::DomainParticipantListener* listener) {
  if (domain_id < 0 || domain_id > kMaxDomainId)
    throw TransportError("DDS: domain id " + std::to_string(domain_id) + " outside 0.." + std::to_string(kMaxDomainId));
  load_profiles(qos_file);
  auto state = std::make_shared<detail::ParticipantState>();
  state->profile = std::string(participant_profile);
  state->domain_id = domain_id;
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(state->profile, qos) != ReturnCode_t::RETCODE_OK)
    throw TransportError("DDS: participant profile '" + state->profile + "' not found in " + qos_file.string());
  // Addresses and ports of a deployment across machines (dds.yaml `network`): locators only.
  if (network && !network->empty()) detail::apply_network(*network, role, state->profile, qos);
  if (security) {
    // The security files depend on the role and the run directory, not on the QoS: they are
    // participant properties added here to the XML profile's QoS (docs/decisions.md).
    for (auto& [name, value] : security->participant_properties())
      qos.properties().properties().emplace_back(name, value);
    state->security_role = security->role;
  }
  state->participant = factory->create_participant(domain_id, qos, listener, fdds::StatusMask::none());
  if (!state->participant)
    throw TransportError("DDS: cannot create participant from profile '" + state->profile + "' (file " +
                         qos_file.string() + ", domain " + std::to_string(domain_id) +
                         (security ? ", DDS Security role '" + security->role + "' from " + security->dir.string() +
                                         ": certificate, key, governance or permissions rejected (see the Fast DDS log)"
                                   : std::string()) +
                         (network && !network->empty()
                              ? ", network: discovery server '" + network->discovery_server + "', TCP port " +
                                    std::to_string(network->tcp_port_for(role)) + " (in use?)"
                              : std::string()) +
                         ")");
  state->publisher = state->participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  state->subscriber = state->participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (!state->publisher || !state->subscriber) throw TransportError("DDS: cannot create publisher/subscriber");
  spdlog::debug("DDS participant '{}' on domain {}{}", state->profile, domain_id,
                security ? ", secured as " + security->role : std::string());
  return state;
}

}  // namespace

Participant::Participant(const DdsConfig& config, fdds::DomainParticipantListener* listener)
    : state_(make_participant(config.qos_file, config.participant_profile, config.domain_id,
                              config.security.enabled ? &config.security : nullptr, &config.network,
                              config.security.role, listener)) {}

Participant::Participant(const std::filesystem::path& qos_file, std::string_view participant_profile, int domain_id)
    : state_(make_participant(qos_file, participant_profile, domain_id, nullptr, nullptr, {}, nullptr)) {}

Participant::Participant(const std::filesystem::path& qos_file, std::string_view participant_profile, int domain_id,
                         const DdsSecurity* security, fdds::DomainParticipantListener* listener)
    : state_(make_participant(qos_file, participant_profile, domain_id, security, nullptr, {}, listener)) {}

Participant::~Participant() = default;
Participant::Participant(Participant&&) noexcept = default;
Participant& Participant::operator=(Participant&&) noexcept = default;

int Participant::domain_id() const { return state_->domain_id; }
const std::string& Participant::profile() const { return state_->profile; }
const std::string& Participant::security_role() const { return state_->security_role; }
fdds::DomainParticipant* Participant::native() const { return state_->participant; }

}  // namespace roadfleet::transport
