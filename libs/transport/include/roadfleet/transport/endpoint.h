#pragma once
// Typed DDS writers/readers over the fastddsgen types, created from a topic name and an
// XML profile name (QoS from config/dds/qos_profiles.xml, never from code).
//
//   Participant p(cfg);
//   Publisher<fleet::SectionProfile> pub(p, topics::kSectionProfiles);
//   Subscriber<fleet::SectionProfile> sub(p, topics::kSectionProfiles,
//                                         [](const fleet::SectionProfile& s) { ... });
//
// Callbacks run on a Fast DDS listener thread: keep them short and thread-safe. An
// exception escaping a callback is logged and swallowed.
#include <array>
#include <chrono>
#include <cstddef>
#include <functional>
#include <memory>
#include <string_view>

#include "roadfleet/transport/names.h"
#include "roadfleet/transport/participant.h"
#include "roadfleet/transport/types.h"

namespace eprosima::fastdds::dds {
class DataWriter;
class DataReader;
}  // namespace eprosima::fastdds::dds

namespace roadfleet::transport {

/// A registered instance of a keyed topic (wraps the 16-byte RTPS instance handle).
struct InstanceHandle {
  std::array<unsigned char, 16> value{};
  bool valid = false;
};

/// A DataWriter's identity as a reader sees it: its GUID in hex (32 digits). The same
/// writer has the same id in every participant (the RTPS GUID).
using WriterId = std::string;

namespace detail {

/// Untyped writer core (implemented in endpoint.cpp); samples are passed as void*.
class WriterCore {
 public:
  /// Takes ownership of `type`. Throws TransportError naming topic and profile.
  WriterCore(const Participant& participant, std::string_view topic, std::string_view profile,
             eprosima::fastdds::dds::TopicDataType* type);
  ~WriterCore();
  WriterCore(const WriterCore&) = delete;
  WriterCore& operator=(const WriterCore&) = delete;

  bool write(const void* sample);
  bool write(const void* sample, const InstanceHandle& handle);
  InstanceHandle register_instance(const void* sample);
  bool dispose(const void* sample);
  bool unregister(const void* sample);
  std::size_t matched() const;
  bool wait_for_matched(std::size_t n, std::chrono::milliseconds timeout) const;
  bool wait_for_acknowledgments(std::chrono::milliseconds timeout) const;
  bool assert_liveliness();
  WriterId id() const;
  eprosima::fastdds::dds::DataWriter* native() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Untyped reader core; `on_sample` gets a pointer to the deserialized sample and the
/// writer that sent it (WriterId); `on_writer` (optional) hears writers come and go.
class ReaderCore {
 public:
  ReaderCore(const Participant& participant, std::string_view topic, std::string_view profile,
             eprosima::fastdds::dds::TopicDataType* type, std::function<void(const void*, const WriterId&)> on_sample,
             std::function<void(const WriterId&, bool alive)> on_writer = {});
  ~ReaderCore();
  ReaderCore(const ReaderCore&) = delete;
  ReaderCore& operator=(const ReaderCore&) = delete;

  std::size_t matched() const;
  bool wait_for_matched(std::size_t n, std::chrono::milliseconds timeout) const;
  std::size_t received() const;
  std::size_t disposed() const;
  eprosima::fastdds::dds::DataReader* native() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace detail

/// Typed DataWriter. For keyed topics the key fields of the sample select the instance.
template <class T>
class Publisher {
 public:
  Publisher(const Participant& participant, const TopicSpec& spec)
      : Publisher(participant, spec.name, spec.writer_profile) {}
  Publisher(const Participant& participant, std::string_view topic, std::string_view writer_profile)
      : core_(participant, topic, writer_profile, detail::make_type(static_cast<const T*>(nullptr))) {}

  /// Writes one sample; false on error or when a reliable keep-all history stays full past
  /// the profile's max_blocking_time.
  bool write(const T& sample) { return core_.write(&sample); }
  /// Writes to a previously registered instance (skips key hashing).
  bool write(const T& sample, const InstanceHandle& handle) { return core_.write(&sample, handle); }
  /// Registers the instance of `sample`'s key; invalid handle on error or unkeyed type.
  InstanceHandle register_instance(const T& sample) { return core_.register_instance(&sample); }
  /// Disposes the instance with `sample`'s key (readers see it as NOT_ALIVE_DISPOSED).
  bool dispose(const T& sample) { return core_.dispose(&sample); }
  /// Unregisters the instance (frees writer resources; transient-local state is dropped).
  bool unregister(const T& sample) { return core_.unregister(&sample); }

  /// Number of matched DataReaders.
  std::size_t matched() const { return core_.matched(); }
  /// Waits until at least n readers matched; false on timeout.
  bool wait_for_matched(std::size_t n, std::chrono::milliseconds timeout) const {
    return core_.wait_for_matched(n, timeout);
  }
  /// Waits until every matched reliable reader acknowledged all samples; false on timeout.
  bool wait_for_acknowledgments(std::chrono::milliseconds timeout) const {
    return core_.wait_for_acknowledgments(timeout);
  }
  /// Asserts the writer's liveliness (MANUAL_BY_TOPIC profiles: between samples).
  bool assert_liveliness() { return core_.assert_liveliness(); }
  /// This writer's id, as readers see it (WatchingSubscriber).
  WriterId id() const { return core_.id(); }
  eprosima::fastdds::dds::DataWriter* native() const { return core_.native(); }

 private:
  detail::WriterCore core_;
};

/// Typed DataReader delivering every valid sample to a callback (listener thread).
template <class T>
class Subscriber {
 public:
  using Callback = std::function<void(const T&)>;

  Subscriber(const Participant& participant, const TopicSpec& spec, Callback on_sample)
      : Subscriber(participant, spec.name, spec.reader_profile, std::move(on_sample)) {}
  Subscriber(const Participant& participant, std::string_view topic, std::string_view reader_profile,
             Callback on_sample)
      : core_(participant, topic, reader_profile, detail::make_type(static_cast<const T*>(nullptr)),
              [cb = std::move(on_sample)](const void* p, const WriterId&) { cb(*static_cast<const T*>(p)); }) {}

  std::size_t matched() const { return core_.matched(); }
  bool wait_for_matched(std::size_t n, std::chrono::milliseconds timeout) const {
    return core_.wait_for_matched(n, timeout);
  }
  /// Valid samples delivered to the callback so far.
  std::size_t received() const { return core_.received(); }
  /// Samples without data seen (instance disposed or unregistered by all writers).
  std::size_t disposed() const { return core_.disposed(); }
  eprosima::fastdds::dds::DataReader* native() const { return core_.native(); }

 private:
  detail::ReaderCore core_;
};

/// A DataReader that also says which writer sent each sample and when a writer comes or
/// goes: `on_writer(id, false)` when the writer is unmatched (it left, or its participant's
/// lease expired) or its liveliness is lost (the profile's liveliness lease: a killed
/// process), `on_writer(id, true)` when it is matched or alive again. Both run on the
/// listener thread. What services build membership on (services/common peer_watch.h).
template <class T>
class WatchingSubscriber {
 public:
  using Callback = std::function<void(const T&, const WriterId&)>;
  using WriterCallback = std::function<void(const WriterId&, bool alive)>;

  WatchingSubscriber(const Participant& participant, const TopicSpec& spec, Callback on_sample,
                     WriterCallback on_writer)
      : core_(participant, spec.name, spec.reader_profile, detail::make_type(static_cast<const T*>(nullptr)),
              [cb = std::move(on_sample)](const void* p, const WriterId& w) { cb(*static_cast<const T*>(p), w); },
              std::move(on_writer)) {}

  std::size_t matched() const { return core_.matched(); }
  std::size_t received() const { return core_.received(); }
  eprosima::fastdds::dds::DataReader* native() const { return core_.native(); }

 private:
  detail::ReaderCore core_;
};

}  // namespace roadfleet::transport
