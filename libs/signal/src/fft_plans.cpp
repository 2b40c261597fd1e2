#include "fft_plans.h"

#include <algorithm>
#include <map>
#include <memory>
#include <utility>

namespace roadfleet::fft {
namespace {

bool is_complex(Transform t) { return t == Transform::complex_forward || t == Transform::complex_backward; }

}  // namespace

Plan::Plan(Transform t, std::size_t size) : transform(t), n(size) {
  fft_.SetFlag(Eigen::FFT<double>::Unscaled);
  fft_.SetFlag(Eigen::FFT<double>::HalfSpectrum);
  if (is_complex(t)) {
    spectrum_.resize(n);
    out_.resize(n);  // kissfft transforms out of place
  } else {
    real_.resize(n);
    real = real_.data();
    spectrum_.resize(n / 2 + 1);
  }
  spectrum = spectrum_.data();
}

void Plan::execute() {
  const auto N = static_cast<Eigen::Index>(n);
  switch (transform) {
    case Transform::complex_forward:
      fft_.fwd(out_.data(), spectrum, N);
      std::copy(out_.begin(), out_.end(), spectrum);
      break;
    case Transform::complex_backward:
      fft_.inv(out_.data(), spectrum, N);
      std::copy(out_.begin(), out_.end(), spectrum);
      break;
    case Transform::real_to_complex:
      fft_.fwd(spectrum, real, N);
      break;
    case Transform::complex_to_real:
      fft_.inv(real, spectrum, N);
      break;
  }
}

std::size_t fast_length_at_least(std::size_t n) {
  std::size_t best = 2;
  while (best < n) best <<= 1;  // a power of two bounds the search
  for (std::size_t p5 = 2; p5 < best; p5 *= 5)
    for (std::size_t p3 = p5; p3 < best; p3 *= 3) {
      std::size_t m = p3;
      while (m < n) m <<= 1;
      best = std::min(best, m);
    }
  return best;
}

Plan& plan_for(Transform transform, std::size_t n) {
  // A few dozen sizes per thread. Bounded by points held (buffers and twiddles are a few
  // times that many values: a few MB per thread at the bound).
  constexpr std::size_t kMaxPlans = 64, kMaxPoints = std::size_t{1} << 19;
  using Key = std::pair<Transform, std::size_t>;
  thread_local std::map<Key, std::unique_ptr<Plan>> plans;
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
    it = plans.emplace(key, std::make_unique<Plan>(transform, n)).first;
    points += n;
  }
  last = key;
  return *it->second;
}

}  // namespace roadfleet::fft
