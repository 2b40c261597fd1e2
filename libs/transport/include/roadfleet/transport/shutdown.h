#pragma once
#include <chrono>

namespace roadfleet::transport {

/// Catches SIGINT and SIGTERM (installed in the constructor, previous handlers restored in
/// the destructor) so that service mains can wait for them and shut down cleanly.
/// The handler only sets a flag and writes to a self-pipe (async-signal-safe).
/// One instance per process at a time.
class ShutdownSignal {
 public:
  ShutdownSignal();
  ~ShutdownSignal();
  ShutdownSignal(const ShutdownSignal&) = delete;
  ShutdownSignal& operator=(const ShutdownSignal&) = delete;

  /// True once a signal arrived or request() was called.
  bool requested() const;
  /// Signal number received (SIGINT/SIGTERM), 0 if none or requested programmatically.
  int signal_number() const;
  /// Blocks until shutdown is requested.
  void wait() const;
  /// Blocks at most `timeout`; returns requested().
  bool wait_for(std::chrono::milliseconds timeout) const;
  /// Requests shutdown from code (e.g. a fatal error in a worker thread).
  void request();
};

}  // namespace roadfleet::transport
