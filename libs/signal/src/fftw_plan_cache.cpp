#include "fftw_plan_cache.h"

#include <map>
#include <memory>
#include <mutex>
#include <utility>

namespace roadfleet::fftw {
namespace {

std::mutex& planner_mutex() {
  static std::mutex m;
  return m;
}

struct OwnedPlan : Plan {
  OwnedPlan(Transform t, std::size_t size) : Plan{t, size} {
    const std::lock_guard lock(planner_mutex());
    const int len = static_cast<int>(n);
    switch (transform) {
      case Transform::complex_forward:
      case Transform::complex_backward: {
        fftw_complex* c = fftw_alloc_complex(n);
        spectrum = reinterpret_cast<std::complex<double>*>(c);  // FFTW's documented layout
        plan = fftw_plan_dft_1d(len, c, c, transform == Transform::complex_forward ? FFTW_FORWARD : FFTW_BACKWARD,
                                FFTW_ESTIMATE);
        break;
      }
      case Transform::real_to_complex:
      case Transform::complex_to_real: {
        real = fftw_alloc_real(n);
        fftw_complex* c = fftw_alloc_complex(n / 2 + 1);
        spectrum = reinterpret_cast<std::complex<double>*>(c);
        plan = transform == Transform::real_to_complex ? fftw_plan_dft_r2c_1d(len, real, c, FFTW_ESTIMATE)
                                                       : fftw_plan_dft_c2r_1d(len, c, real, FFTW_ESTIMATE);
        break;
      }
    }
  }
  ~OwnedPlan() {
    const std::lock_guard lock(planner_mutex());
    fftw_destroy_plan(plan);
    if (real) fftw_free(real);
    if (spectrum) fftw_free(spectrum);
  }
  OwnedPlan(const OwnedPlan&) = delete;
  OwnedPlan& operator=(const OwnedPlan&) = delete;
};

}  // namespace

const Plan& plan_for(Transform transform, std::size_t n) {
  // Sizes of the signal library's choosing (powers of two, smooth lengths): a few dozen
  // per thread. Bounded by points held (buffers and FFTW's twiddles are a few times that
  // many values: a few MB per thread at the bound).
  constexpr std::size_t kMaxPlans = 64, kMaxPoints = std::size_t{1} << 19;
  using Key = std::pair<Transform, std::size_t>;
  thread_local std::map<Key, std::unique_ptr<OwnedPlan>> plans;
  thread_local std::size_t points = 0;
  thread_local Key last{};
  const Key key{transform, n};
  auto it = plans.find(key);
  if (it == plans.end()) {
    for (auto victim = plans.begin(); victim != plans.end() && (plans.size() >= kMaxPlans || points + n > kMaxPoints);) {
      if (victim->first == last) {
        ++victim;
        continue;
      }
      points -= victim->second->n;
      victim = plans.erase(victim);
    }
    it = plans.emplace(key, std::make_unique<OwnedPlan>(transform, n)).first;
    points += n;
  }
  last = key;
  return *it->second;
}

}  // namespace roadfleet::fftw
