#include "roadfleet/fleet_solver/worker_pool.h"

namespace roadfleet::services {

WorkerPool::WorkerPool(std::size_t threads) {
  for (std::size_t i = 0; i < threads; ++i) threads_.emplace_back([this] { loop(); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard lk(mu_);
    stop_ = true;
  }
  cv_.notify_all();
  for (auto& t : threads_) t.join();
}

void WorkerPool::loop() {
  std::unique_lock lk(mu_);
  while (true) {
    cv_.wait(lk, [this] { return stop_ || !tasks_.empty(); });
    if (stop_) return;
    auto task = std::move(tasks_.front());
    tasks_.pop_front();
    ++running_;
    lk.unlock();
    task();
    lk.lock();
    --running_;
    done_cv_.notify_all();
  }
}

void WorkerPool::run_all(std::vector<std::function<void()>> tasks) {
  std::unique_lock lk(mu_);
  for (auto& t : tasks) tasks_.push_back(std::move(t));
  cv_.notify_all();
  while (!tasks_.empty()) {  // the caller works too
    auto task = std::move(tasks_.front());
    tasks_.pop_front();
    lk.unlock();
    task();
    lk.lock();
  }
  done_cv_.wait(lk, [this] { return tasks_.empty() && running_ == 0; });
}

}  // namespace roadfleet::services
