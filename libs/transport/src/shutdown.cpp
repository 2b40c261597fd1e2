#include "roadfleet/transport/shutdown.h"

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <stdexcept>

namespace roadfleet::transport {
namespace {

std::atomic<int> g_signal{0};
std::atomic<bool> g_requested{false};
int g_pipe[2] = {-1, -1};
struct sigaction g_old_int {};
struct sigaction g_old_term {};
std::atomic<bool> g_installed{false};

void on_signal(int sig) {
  g_signal.store(sig);
  g_requested.store(true);
  if (g_pipe[1] >= 0) {
    const char c = 1;
    [[maybe_unused]] auto n = ::write(g_pipe[1], &c, 1);  // async-signal-safe
  }
}

}  // namespace

ShutdownSignal::ShutdownSignal() {
  if (g_installed.exchange(true)) throw std::logic_error("ShutdownSignal: only one instance per process");
  g_signal = 0;
  g_requested = false;
  if (::pipe2(g_pipe, O_CLOEXEC | O_NONBLOCK) != 0) throw std::runtime_error("ShutdownSignal: pipe2 failed");
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  ::sigaction(SIGINT, &sa, &g_old_int);
  ::sigaction(SIGTERM, &sa, &g_old_term);
}

ShutdownSignal::~ShutdownSignal() {
  ::sigaction(SIGINT, &g_old_int, nullptr);
  ::sigaction(SIGTERM, &g_old_term, nullptr);
  ::close(g_pipe[0]);
  ::close(g_pipe[1]);
  g_pipe[0] = g_pipe[1] = -1;
  g_installed = false;
}

bool ShutdownSignal::requested() const { return g_requested.load(); }
int ShutdownSignal::signal_number() const { return g_signal.load(); }

void ShutdownSignal::request() {
  g_requested.store(true);
  const char c = 1;
  [[maybe_unused]] auto n = ::write(g_pipe[1], &c, 1);
}

bool ShutdownSignal::wait_for(std::chrono::milliseconds timeout) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!requested()) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) break;
    // The pipe is never drained, so once written it stays readable for every waiter.
    pollfd fd{g_pipe[0], POLLIN, 0};
    const int r = ::poll(&fd, 1, static_cast<int>(std::min<long long>(left.count(), 1000)));
    if (r < 0 && errno != EINTR) break;
  }
  return requested();
}

void ShutdownSignal::wait() const {
  while (!wait_for(std::chrono::hours(1))) {
  }
}

}  // namespace roadfleet::transport
