#pragma once
// A fixed set of threads for the fleet-solver's CPU-heavy per-pass work (map matching and
// encoding a batch of passes, solver_core.h): run_all hands a batch of tasks to the pool
// and to the calling thread and returns when every task is done. Threads live as long as
// the pool (their thread_local caches, e.g. the FFT plans of libs/signal, with them).
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace roadfleet::services {

class WorkerPool {
 public:
  /// `threads` helpers besides the caller of run_all (0: run_all runs everything itself).
  explicit WorkerPool(std::size_t threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  /// Runs every task once, on the helpers and the calling thread; returns when all are
  /// done. Tasks must not throw (catch inside). One run_all at a time.
  void run_all(std::vector<std::function<void()>> tasks);
  std::size_t helpers() const { return threads_.size(); }

 private:
  void loop();
  std::mutex mu_;
  std::condition_variable cv_, done_cv_;
  std::deque<std::function<void()>> tasks_;
  std::size_t running_ = 0;
  bool stop_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace roadfleet::services
