#include "roadfleet/transport/endpoint.h"

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <spdlog/spdlog.h>

#include <atomic>
#include <condition_variable>
#include <mutex>

#include "participant_state.h"

namespace fdds = eprosima::fastdds::dds;  // not "dds": Fast DDS 2.9 declares a global ::dds
using eprosima::fastrtps::types::ReturnCode_t;

namespace roadfleet::transport::detail {
namespace {

fdds::InstanceHandle_t to_native(const InstanceHandle& h) {
  fdds::InstanceHandle_t n;
  if (!h.valid) return n;
  for (std::size_t i = 0; i < 16; ++i) n.value[i] = h.value[i];
  return n;
}

InstanceHandle from_native(const fdds::InstanceHandle_t& n) {
  InstanceHandle h;
  if (!n.isDefined()) return h;
  for (std::size_t i = 0; i < 16; ++i) h.value[i] = n.value[i];
  h.valid = true;
  return h;
}

/// Matched-count bookkeeping shared by writer and reader listeners.
struct MatchCounter {
  mutable std::mutex mutex;
  mutable std::condition_variable cv;
  std::size_t count = 0;

  void set(int current) {
    {
      std::lock_guard lock(mutex);
      count = current < 0 ? 0 : static_cast<std::size_t>(current);
    }
    cv.notify_all();
  }
  std::size_t get() const {
    std::lock_guard lock(mutex);
    return count;
  }
  bool wait(std::size_t n, std::chrono::milliseconds timeout) const {
    std::unique_lock lock(mutex);
    return cv.wait_for(lock, timeout, [&] { return count >= n; });
  }
};

WriterId writer_id(const fdds::InstanceHandle_t& h) {
  static const char* digits = "0123456789abcdef";
  WriterId id;
  if (!h.isDefined()) return id;
  id.reserve(32);
  for (std::size_t i = 0; i < 16; ++i) {
    id.push_back(digits[h.value[i] >> 4]);
    id.push_back(digits[h.value[i] & 0xF]);
  }
  return id;
}

eprosima::fastrtps::Duration_t to_duration(std::chrono::milliseconds ms) {
  const auto sec = static_cast<int32_t>(ms.count() / 1000);
  const auto nsec = static_cast<uint32_t>((ms.count() % 1000) * 1000000);
  return eprosima::fastrtps::Duration_t(sec, nsec);
}

}  // namespace

// ---------------------------------------------------------------- writer

struct WriterCore::Impl : fdds::DataWriterListener {
  std::shared_ptr<ParticipantState> state;
  fdds::Topic* topic = nullptr;
  fdds::DataWriter* writer = nullptr;
  std::string topic_name;
  MatchCounter matched;

  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& info) override {
    matched.set(info.current_count);
  }
};

namespace {
// Why Fast DDS returns no endpoint: the QoS, or, when secured, the role's permissions.
std::string refusal_reasons(const ParticipantState& state) {
  if (state.security_role.empty()) return "unknown profile or inconsistent QoS";
  return "not permitted to DDS Security role '" + state.security_role +
         "' (config/dds/security/permissions/" + state.security_role + ".xml), or unknown profile or inconsistent QoS";
}
}  // namespace

WriterCore::WriterCore(const Participant& participant, std::string_view topic, std::string_view profile,
                       fdds::TopicDataType* type)
    : impl_(std::make_unique<Impl>()) {
  impl_->state = participant.state();
  impl_->topic_name = std::string(topic);
  impl_->topic = impl_->state->acquire_topic(impl_->topic_name, type);
  impl_->writer = impl_->state->publisher->create_datawriter_with_profile(impl_->topic, std::string(profile),
                                                                          impl_.get(), fdds::StatusMask::all());
  if (!impl_->writer) {
    impl_->state->release_topic(impl_->topic);
    throw TransportError("DDS: cannot create DataWriter for topic '" + impl_->topic_name + "' from profile '" +
                         std::string(profile) + "' (" + refusal_reasons(*impl_->state) + ", see Fast DDS log)");
  }
}

WriterCore::~WriterCore() {
  if (!impl_) return;
  impl_->writer->set_listener(nullptr);
  impl_->state->publisher->delete_datawriter(impl_->writer);
  impl_->state->release_topic(impl_->topic);
}

bool WriterCore::write(const void* sample) {
  // Fast DDS 2.9 pitfall: a reliable KEEP_ALL writer whose history is full sometimes fails
  // write() at once ("Attempting to add Data to Full WriterCache") instead of blocking for
  // max_blocking_time. Wait for the readers' acknowledgements and retry a few times.
  for (int attempt = 0; attempt < 4; ++attempt) {
    if (impl_->writer->write(const_cast<void*>(sample))) return true;
    if (impl_->writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(1, 0)) != ReturnCode_t::RETCODE_OK &&
        impl_->matched.get() == 0)
      break;
  }
  spdlog::warn("DDS write failed on topic '{}'", impl_->topic_name);
  return false;
}

bool WriterCore::write(const void* sample, const InstanceHandle& handle) {
  const auto rc = impl_->writer->write(const_cast<void*>(sample), to_native(handle));
  if (rc != ReturnCode_t::RETCODE_OK) spdlog::warn("DDS write failed on topic '{}' (code {})", impl_->topic_name, rc());
  return rc == ReturnCode_t::RETCODE_OK;
}

InstanceHandle WriterCore::register_instance(const void* sample) {
  return from_native(impl_->writer->register_instance(const_cast<void*>(sample)));
}

bool WriterCore::dispose(const void* sample) {
  return impl_->writer->dispose(const_cast<void*>(sample), fdds::HANDLE_NIL) == ReturnCode_t::RETCODE_OK;
}

bool WriterCore::unregister(const void* sample) {
  return impl_->writer->unregister_instance(const_cast<void*>(sample), fdds::HANDLE_NIL) == ReturnCode_t::RETCODE_OK;
}

std::size_t WriterCore::matched() const { return impl_->matched.get(); }

bool WriterCore::wait_for_matched(std::size_t n, std::chrono::milliseconds timeout) const {
  return impl_->matched.wait(n, timeout);
}

bool WriterCore::wait_for_acknowledgments(std::chrono::milliseconds timeout) const {
  return impl_->writer->wait_for_acknowledgments(to_duration(timeout)) == ReturnCode_t::RETCODE_OK;
}

bool WriterCore::assert_liveliness() { return impl_->writer->assert_liveliness() == ReturnCode_t::RETCODE_OK; }

WriterId WriterCore::id() const { return writer_id(impl_->writer->get_instance_handle()); }

fdds::DataWriter* WriterCore::native() const { return impl_->writer; }

// ---------------------------------------------------------------- reader

struct ReaderCore::Impl : fdds::DataReaderListener {
  std::shared_ptr<ParticipantState> state;
  fdds::Topic* topic = nullptr;
  fdds::DataReader* reader = nullptr;
  std::string topic_name;
  fdds::TypeSupport type;
  void* buffer = nullptr;  // one reusable sample, only touched on the listener thread
  std::function<void(const void*, const WriterId&)> on_sample;
  std::function<void(const WriterId&, bool)> on_writer;
  MatchCounter matched;
  std::atomic<std::size_t> received{0};
  std::atomic<std::size_t> disposed{0};
  std::mutex callback_mutex;  // held while delivering; the destructor takes it to stop delivery
  bool alive = true;

  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& info) override {
    matched.set(info.current_count);
    if (info.current_count_change != 0) writer_event(info.last_publication_handle, info.current_count_change > 0);
  }

  void on_liveliness_changed(fdds::DataReader*, const fdds::LivelinessChangedStatus& info) override {
    if (info.alive_count_change > 0) writer_event(info.last_publication_handle, true);
    if (info.not_alive_count_change > 0) writer_event(info.last_publication_handle, false);
  }

  void writer_event(const fdds::InstanceHandle_t& handle, bool alive) {
    spdlog::debug("DDS topic '{}': writer {} {}", topic_name, writer_id(handle), alive ? "alive" : "gone");
    if (!on_writer) return;
    std::lock_guard lock(callback_mutex);
    if (!this->alive) return;
    try {
      on_writer(writer_id(handle), alive);
    } catch (const std::exception& e) {
      spdlog::error("DDS writer callback on topic '{}' threw: {}", topic_name, e.what());
    }
  }

  void on_data_available(fdds::DataReader* r) override {
    std::lock_guard lock(callback_mutex);
    if (!alive) return;
    fdds::SampleInfo info;
    while (r->take_next_sample(buffer, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) {
        ++disposed;
        continue;
      }
      ++received;
      try {
        on_sample(buffer, writer_id(info.publication_handle));
      } catch (const std::exception& e) {
        spdlog::error("DDS callback on topic '{}' threw: {}", topic_name, e.what());
      } catch (...) {
        spdlog::error("DDS callback on topic '{}' threw", topic_name);
      }
      // The reused sample keeps the capacity of the largest one ever received: after an
      // oversized (possibly hostile) sample, start again from an empty one.
      if (type->getSerializedSizeProvider(buffer)() > kReusedSampleBytes) {
        type.delete_data(buffer);
        buffer = type.create_data();
      }
    }
  }
  static constexpr std::uint32_t kReusedSampleBytes = 16u << 20;
};

ReaderCore::ReaderCore(const Participant& participant, std::string_view topic, std::string_view profile,
                       fdds::TopicDataType* type, std::function<void(const void*, const WriterId&)> on_sample,
                       std::function<void(const WriterId&, bool)> on_writer)
    : impl_(std::make_unique<Impl>()) {
  impl_->state = participant.state();
  impl_->topic_name = std::string(topic);
  impl_->on_sample = std::move(on_sample);
  impl_->on_writer = std::move(on_writer);
  impl_->topic = impl_->state->acquire_topic(impl_->topic_name, type);
  impl_->type = impl_->state->participant->find_type(impl_->topic->get_type_name());
  impl_->buffer = impl_->type.create_data();
  impl_->reader = impl_->state->subscriber->create_datareader_with_profile(impl_->topic, std::string(profile),
                                                                           impl_.get(), fdds::StatusMask::all());
  if (!impl_->reader) {
    impl_->type.delete_data(impl_->buffer);
    impl_->state->release_topic(impl_->topic);
    throw TransportError("DDS: cannot create DataReader for topic '" + impl_->topic_name + "' from profile '" +
                         std::string(profile) + "' (" + refusal_reasons(*impl_->state) + ", see Fast DDS log)");
  }
}

ReaderCore::~ReaderCore() {
  if (!impl_) return;
  {
    std::lock_guard lock(impl_->callback_mutex);  // waits for a running callback
    impl_->alive = false;
  }
  impl_->reader->set_listener(nullptr);
  impl_->state->subscriber->delete_datareader(impl_->reader);
  impl_->type.delete_data(impl_->buffer);
  impl_->state->release_topic(impl_->topic);
}

std::size_t ReaderCore::matched() const { return impl_->matched.get(); }
bool ReaderCore::wait_for_matched(std::size_t n, std::chrono::milliseconds timeout) const {
  return impl_->matched.wait(n, timeout);
}
std::size_t ReaderCore::received() const { return impl_->received.load(); }
std::size_t ReaderCore::disposed() const { return impl_->disposed.load(); }
fdds::DataReader* ReaderCore::native() const { return impl_->reader; }

}  // namespace roadfleet::transport::detail
