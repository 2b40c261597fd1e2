#include "roadfleet/signal/butterworth.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <numbers>
#include <stdexcept>

namespace roadfleet {
namespace {

void check_design(int order, double cutoff_hz, double sample_rate_hz) {
  if (order < 2 || order % 2 != 0 || order > 16)
    throw std::invalid_argument("butterworth: order must be even, 2..16, got " + std::to_string(order));
  if (!(sample_rate_hz > 0) || !(cutoff_hz > 0) || !(cutoff_hz < 0.5 * sample_rate_hz))
    throw std::invalid_argument("butterworth: cut-off must lie in (0, fs/2), got " +
                                std::to_string(cutoff_hz) + " Hz at fs " + std::to_string(sample_rate_hz));
}

// Analogue prototype pole pair k of an order-N Butterworth: s^2 + 2 zeta s + 1 with
// zeta = sin((2k+1) pi / 2N); mapped by the bilinear transform with K = tan(pi fc/fs).
std::vector<Biquad> design(int order, double cutoff_hz, double sample_rate_hz, bool high_pass) {
  check_design(order, cutoff_hz, sample_rate_hz);
  const double K = std::tan(std::numbers::pi * cutoff_hz / sample_rate_hz);
  std::vector<Biquad> sections;
  for (int k = 0; k < order / 2; ++k) {
    const double zeta = std::sin((2.0 * k + 1.0) * std::numbers::pi / (2.0 * order));
    const double norm = 1.0 / (1.0 + 2.0 * zeta * K + K * K);
    Biquad q{};
    if (high_pass) {
      q.b0 = norm;
      q.b1 = -2.0 * norm;
      q.b2 = norm;
    } else {
      q.b0 = K * K * norm;
      q.b1 = 2.0 * q.b0;
      q.b2 = q.b0;
    }
    q.a1 = 2.0 * (K * K - 1.0) * norm;
    q.a2 = (1.0 - 2.0 * zeta * K + K * K) * norm;
    sections.push_back(q);
  }
  return sections;
}

void filter_in_place(std::span<const Biquad> sections, std::vector<double>& y) {
  for (const Biquad& q : sections) {
    // Transposed direct form II, started at the steady state of the first sample so a
    // signal that begins away from zero does not ring.
    const double x0 = y.empty() ? 0.0 : y.front();
    const double dc = (q.b0 + q.b1 + q.b2) / (1.0 + q.a1 + q.a2);
    const double y0 = dc * x0;
    double z1 = y0 - q.b0 * x0;
    double z2 = q.b2 * x0 - q.a2 * y0;
    for (double& v : y) {
      const double x = v;
      const double out = q.b0 * x + z1;
      z1 = q.b1 * x - q.a1 * out + z2;
      z2 = q.b2 * x - q.a2 * out;
      v = out;
    }
  }
}

}  // namespace

std::vector<Biquad> butterworth_lowpass(int order, double cutoff_hz, double sample_rate_hz) {
  return design(order, cutoff_hz, sample_rate_hz, false);
}

std::vector<Biquad> butterworth_highpass(int order, double cutoff_hz, double sample_rate_hz) {
  return design(order, cutoff_hz, sample_rate_hz, true);
}

std::vector<double> filter(std::span<const Biquad> sections, std::span<const double> x) {
  std::vector<double> y(x.begin(), x.end());
  for (const Biquad& q : sections) {
    double z1 = 0.0, z2 = 0.0;
    for (double& v : y) {
      const double in = v;
      const double out = q.b0 * in + z1;
      z1 = q.b1 * in - q.a1 * out + z2;
      z2 = q.b2 * in - q.a2 * out;
      v = out;
    }
  }
  return y;
}

namespace {

// Samples of odd reflection at each end of a signal of n samples (filtfilt's header).
std::size_t filtfilt_padding(std::span<const Biquad> sections, std::size_t n) {
  // Slowest pole radius sets how long the start-up transient lasts.
  double slowest = 0.0;
  for (const Biquad& q : sections) slowest = std::max(slowest, std::sqrt(std::abs(q.a2)));
  const double tau = slowest < 1.0 ? -1.0 / std::log(std::max(slowest, 1e-12)) : 1e9;
  return std::min<std::size_t>(n - 1, static_cast<std::size_t>(std::ceil(3.0 * tau)) + 6);
}

std::vector<double> padded(std::span<const double> x, std::size_t pad) {
  const std::size_t n = x.size();
  std::vector<double> y;
  y.reserve(n + 2 * pad);
  for (std::size_t i = pad; i >= 1; --i) y.push_back(2.0 * x[0] - x[i]);
  y.insert(y.end(), x.begin(), x.end());
  for (std::size_t i = 1; i <= pad; ++i) y.push_back(2.0 * x[n - 1] - x[n - 1 - i]);
  return y;
}

// filter_in_place of kLanes signals of one length at once, sample-major (y[i * kLanes + l]),
// forward or backward: each lane's arithmetic is filter_in_place's, in its order (vector
// lanes round as scalars do: no fused multiply-add on the base x86-64 target). Two pairs
// of lanes, each one SSE2 register, so that states and coefficients stay in registers.
constexpr std::size_t kLanes = 4;
using Pair = double __attribute__((vector_size(2 * sizeof(double))));

Pair load_pair(const double* p) {
  Pair v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

void filter_lanes_in_place(std::span<const Biquad> sections, std::vector<double>& y, bool backward) {
  const std::size_t n = y.size() / kLanes;
  if (n == 0) return;
  double* const data = y.data();
  for (const Biquad& q : sections) {
    const double dc = (q.b0 + q.b1 + q.b2) / (1.0 + q.a1 + q.a2);
    const Pair b0 = {q.b0, q.b0}, b1 = {q.b1, q.b1}, b2 = {q.b2, q.b2}, a1 = {q.a1, q.a1}, a2 = {q.a2, q.a2};
    const double* first = data + (backward ? n - 1 : 0) * kLanes;
    const Pair x0 = load_pair(first), x1 = load_pair(first + 2);
    const Pair y0 = dc * x0, y1 = dc * x1;
    Pair z1a = y0 - b0 * x0, z2a = b2 * x0 - a2 * y0;
    Pair z1b = y1 - b0 * x1, z2b = b2 * x1 - a2 * y1;
    for (std::size_t step = 0; step < n; ++step) {
      double* v = data + (backward ? n - 1 - step : step) * kLanes;
      const Pair xa = load_pair(v), xb = load_pair(v + 2);
      const Pair outa = b0 * xa + z1a, outb = b0 * xb + z1b;
      z1a = b1 * xa - a1 * outa + z2a;
      z1b = b1 * xb - a1 * outb + z2b;
      z2a = b2 * xa - a2 * outa;
      z2b = b2 * xb - a2 * outb;
      std::memcpy(v, &outa, sizeof outa);
      std::memcpy(v + 2, &outb, sizeof outb);
    }
  }
}

}  // namespace

std::vector<double> filtfilt(std::span<const Biquad> sections, std::span<const double> x) {
  const std::size_t n = x.size();
  if (n < 2) return std::vector<double>(x.begin(), x.end());
  const std::size_t pad = filtfilt_padding(sections, n);
  std::vector<double> y = padded(x, pad);
  filter_in_place(sections, y);
  std::reverse(y.begin(), y.end());
  filter_in_place(sections, y);
  std::reverse(y.begin(), y.end());
  return {y.begin() + static_cast<std::ptrdiff_t>(pad), y.begin() + static_cast<std::ptrdiff_t>(pad + n)};
}

std::vector<std::vector<double>> filtfilt_each(std::span<const Biquad> sections,
                                               std::span<const std::vector<double>> signals) {
  std::vector<std::vector<double>> out(signals.size());
  // Lanes are filled with signals of one length; the rest go one by one.
  std::map<std::size_t, std::vector<std::size_t>> by_length;
  for (std::size_t s = 0; s < signals.size(); ++s) by_length[signals[s].size()].push_back(s);
  for (const auto& [n, members] : by_length) {
    std::size_t done = 0;
    if (n >= 2) {
      const std::size_t pad = filtfilt_padding(sections, n), m = n + 2 * pad;
      std::vector<double> lanes(m * kLanes);
      for (; done + kLanes <= members.size(); done += kLanes) {
        for (std::size_t l = 0; l < kLanes; ++l) {
          const std::vector<double> y = padded(signals[members[done + l]], pad);
          for (std::size_t i = 0; i < m; ++i) lanes[i * kLanes + l] = y[i];
        }
        filter_lanes_in_place(sections, lanes, false);
        filter_lanes_in_place(sections, lanes, true);
        for (std::size_t l = 0; l < kLanes; ++l) {
          std::vector<double>& o = out[members[done + l]];
          o.resize(n);
          for (std::size_t i = 0; i < n; ++i) o[i] = lanes[(pad + i) * kLanes + l];
        }
      }
    }
    for (; done < members.size(); ++done) out[members[done]] = filtfilt(sections, signals[members[done]]);
  }
  return out;
}

}  // namespace roadfleet
