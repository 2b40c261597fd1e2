// Checks the contract "the inner loop allocates nothing per generation": every malloc of
// the process is counted (glibc: forwarded to __libc_malloc; Eigen and operator new both
// end in malloc) between the progress callbacks of generation 2 and generation 12.
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>

#include "roadfleet/optim/cross_entropy.h"

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
}

namespace {
std::atomic<long> g_mallocs{0};
}

extern "C" {
void* malloc(std::size_t n) {
  g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t s) {
  g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, s);
}
void* realloc(void* p, std::size_t n) {
  g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, n);
}
void* aligned_alloc(std::size_t a, std::size_t n) {
  g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(a, n);
}
int posix_memalign(void** p, std::size_t a, std::size_t n) {
  g_mallocs.fetch_add(1, std::memory_order_relaxed);
  *p = __libc_memalign(a, n);
  return *p ? 0 : 12;
}
}

namespace roadfleet {
namespace {

long mallocs_between_generations(unsigned threads, bool bounded, bool batched) {
  CrossEntropyOptions o;
  o.population = 100;
  o.initial_mean = Eigen::VectorXd::Constant(8, 0.5);
  o.initial_std = Eigen::VectorXd::Constant(8, 1.0);
  if (bounded) {
    o.lower = Eigen::VectorXd::Zero(8);
    o.upper = Eigen::VectorXd::Ones(8);
  }
  o.max_generations = 12;
  o.std_tolerance = 0;
  o.threads = threads;
  long at2 = -1, at12 = -1;
  const CrossEntropyCallback cb = [&](const CrossEntropyProgress& p) {
    if (p.generation == 2) at2 = g_mallocs.load();
    if (p.generation == 12) at12 = g_mallocs.load();
    return true;
  };
  if (batched) {
    cross_entropy_minimize(
        [](const Eigen::MatrixXd& x, Eigen::VectorXd& out) { out = x.colwise().squaredNorm().transpose(); }, o, cb);
  } else {
    cross_entropy_minimize([](const Eigen::VectorXd& x) { return x.squaredNorm(); }, o, cb);
  }
  return at12 - at2;
}

TEST(CrossEntropyAllocation, NoneAfterSetup) {
  // Sanity check of the counter itself.
  const long before = g_mallocs.load();
  Eigen::VectorXd v(1000);
  v.setOnes();
  EXPECT_GT(g_mallocs.load(), before);

  EXPECT_EQ(mallocs_between_generations(1, false, true), 0);
  EXPECT_EQ(mallocs_between_generations(1, true, true), 0);
  EXPECT_EQ(mallocs_between_generations(1, true, false), 0);
  EXPECT_EQ(mallocs_between_generations(2, true, false), 0);
}

}  // namespace
}  // namespace roadfleet
