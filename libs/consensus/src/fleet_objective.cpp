#include "roadfleet/consensus/fleet_objective.h"

#include <algorithm>
#include <array>
#include <exception>
#include <cmath>
#include <stdexcept>
#include <thread>
#include <vector>

#include "roadfleet/inverse/invert_half_car.h"

namespace roadfleet {
namespace {

constexpr int K = FleetObjective::kLanes;

struct LaneCoefficients {
  alignas(64) double lever[K], fpa[K], fba[K], ks[K], cs[K], mu[K], inv_kt[K], inv_eff[K];
};

void fill_lanes(std::span<const HalfCarParameters> lanes, bool front, double dt, NewmarkConstants nm,
                LaneCoefficients& c) {
  for (int k = 0; k < K; ++k) {
    const HalfCarParameters& p = lanes[std::min<std::size_t>(k, lanes.size() - 1)];  // pad with the last
    const AxleInverseCoefficients a = front ? front_axle_coefficients(p) : rear_axle_coefficients(p);
    c.lever[k] = a.lever_m, c.fpa[k] = a.force_per_pitch_acc, c.fba[k] = a.force_per_bounce_acc;
    c.ks[k] = a.Ks_N_per_m, c.cs[k] = a.Cs_Ns_per_m, c.mu[k] = a.mu_kg, c.inv_kt[k] = 1.0 / a.Kt_N_per_m;
    c.inv_eff[k] = 1.0 / (a.Ks_N_per_m * dt * dt * nm.beta + a.Cs_Ns_per_m * dt * nm.gamma);
  }
}

// One axle's Newmark state for K trials, and the output of the previous sample (for the
// grid interpolation).
struct AxleLanes {
  alignas(64) double y[K], v[K], a[K], out[K], prev[K];
};

// The axle's state at sample 0 from the body's (Eq. 23-26 with zero relative motion).
[[gnu::always_inline]] inline void start_axle(const LaneCoefficients& c, double a0, double x0, double v0, double th0,
                                              double thd0, double thdd0, AxleLanes& s) {
  for (int k = 0; k < K; ++k) {
    const double force = c.fpa[k] * thdd0 + c.fba[k] * a0;
    s.v[k] = v0 + c.lever[k] * thd0;
    s.y[k] = x0 + c.lever[k] * th0 - force / c.ks[k];
    s.a[k] = a0 + c.lever[k] * thdd0;
    s.out[k] = s.y[k] + (c.mu[k] * s.a[k] - force) * c.inv_kt[k];
  }
}

// One Newmark step of the axle (Eq. 27-31), K trials.
[[gnu::always_inline]] inline void step_axle(const LaneCoefficients& c, double ai, double xi, double vi, double ti,
                                             double tdi, double tddi, double dt, double c_x0, double c_v0,
                                             double c_x1, double c_v1, AxleLanes& s) {
#pragma GCC ivdep
  for (int k = 0; k < K; ++k) {
    s.prev[k] = s.out[k];
    const double force = c.fpa[k] * tddi + c.fba[k] * ai;
    const double y_pred = s.y[k] + dt * s.v[k] + c_x0 * s.a[k];
    const double v_pred = s.v[k] + c_v0 * s.a[k];
    const double g = c.ks[k] * (xi + c.lever[k] * ti) + c.cs[k] * (vi + c.lever[k] * tdi) - force;
    const double acc = (g - c.ks[k] * y_pred - c.cs[k] * v_pred) * c.inv_eff[k];
    s.a[k] = acc;
    s.y[k] = y_pred + c_x1 * acc;
    s.v[k] = v_pred + c_v1 * acc;
    s.out[k] = s.y[k] + (c.mu[k] * acc - force) * c.inv_kt[k];
  }
}

// Grid values whose upper neighbour is sample i, interpolated between samples i-1 and i.
[[gnu::always_inline]] inline const GridSampleEvent* emit_grid(const GridSampleEvent* e, const GridSampleEvent* end,
                                                               std::size_t i, const AxleLanes& s, double* out) {
  for (; e != end && e->hi == i; ++e) {
    const double w = e->weight;
    double* o = out + static_cast<std::size_t>(e->grid) * K;
    for (int k = 0; k < K; ++k) o[k] = (1.0 - w) * s.prev[k] + w * s.out[k];
  }
  return e;
}

// axle_profile (invert_half_car.cpp, Eq. 23-31) for K trials and both axles at once,
// emitting grid values through the interpolation events instead of storing per sample.
// Lane arithmetic is identical to the scalar version's order of operations.
[[gnu::target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")]]
void half_car_kernel(const BodyKinematics& body, NewmarkConstants nm, const LaneCoefficients& cf,
                     const LaneCoefficients& cr, const GridSampleEvent* fe, const GridSampleEvent* fe_end,
                     const GridSampleEvent* re, const GridSampleEvent* re_end, double* __restrict out_f,
                     double* __restrict out_r) {
  const std::size_t n = body.x_m.size();
  const double dt = body.dt_s;
  const double* a = body.a_mps2.data();
  const double* vb = body.v_mps.data();
  const double* xb = body.x_m.data();
  const double* th = body.theta_rad.data();
  const double* thd = body.theta_rate_radps.data();
  const double* thdd = body.theta_acc_radps2.data();
  const double c_v0 = dt * (1.0 - nm.gamma), c_v1 = dt * nm.gamma;
  const double c_x0 = dt * dt * (0.5 - nm.beta), c_x1 = dt * dt * nm.beta;
  AxleLanes front, rear;
  start_axle(cf, a[0], xb[0], vb[0], th[0], thd[0], thdd[0], front);
  start_axle(cr, a[0], xb[0], vb[0], th[0], thd[0], thdd[0], rear);
  for (std::size_t i = 1; i < n; ++i) {
    step_axle(cf, a[i], xb[i], vb[i], th[i], thd[i], thdd[i], dt, c_x0, c_v0, c_x1, c_v1, front);
    step_axle(cr, a[i], xb[i], vb[i], th[i], thd[i], thdd[i], dt, c_x0, c_v0, c_x1, c_v1, rear);
    fe = emit_grid(fe, fe_end, i, front, out_f);
    re = emit_grid(re, re_end, i, rear, out_r);
  }
}

// Per-thread accumulators for one block of K trials: G x K each, lane-minor.
struct Workspace {
  std::vector<double> front, rear, sum, sumsq;  // sum, sumsq: one G x K block per band
  Workspace(std::size_t g, std::size_t bands)
      : front(g * K), rear(g * K), sum(g * K * bands), sumsq(g * K * bands) {}
};

}  // namespace

FleetObjective::FleetObjective(const FleetData& data, FleetObjectiveOptions options)
    : data_(&data), options_(options) {
  if (data.grid_size < 2 || data.passes.empty()) throw std::invalid_argument("FleetObjective: empty fleet data");
  const std::size_t g = data.grid_size;
  const double fs = 1.0 / data.spacing_m;
  if (options_.profile_lowpass_wavelength_m > 0)
    band_ = butterworth_lowpass(4, 1.0 / options_.profile_lowpass_wavelength_m, fs);
  if (options_.profile_highpass_wavelength_m > 0)
    for (const Biquad& b : butterworth_highpass(2, 1.0 / options_.profile_highpass_wavelength_m, fs)) band_.push_back(b);
  trim_ = static_cast<std::size_t>(std::floor(std::max(options_.compared_end_trim_m, 0.0) / data.spacing_m));
  if (2 * trim_ + 2 > g) throw std::invalid_argument("FleetObjective: compared_end_trim_m leaves fewer than 2 grid points");
  const auto& e = options_.band_edges_m;
  if (!valid_band_edges(e, 2 * data.spacing_m))
    throw std::invalid_argument("FleetObjective: band_edges_m needs >= 2 increasing wavelengths above 2 grid spacings");
  for (std::size_t b = 0; b + 1 < e.size(); ++b) {
    std::vector<Biquad> s = butterworth_highpass(2, 1.0 / e[b + 1], fs);
    if (b > 0)
      for (const Biquad& q : butterworth_lowpass(2, 1.0 / e[b], fs)) s.push_back(q);
    split_.push_back(std::move(s));
    step_.push_back(b == 0 ? 1 : std::max<std::size_t>(1, static_cast<std::size_t>(e[b] / (4 * data.spacing_m))));
  }
  centred_index_.resize(g);
  const double mid = 0.5 * static_cast<double>(g - 1);
  for (std::size_t j = 0; j < g; ++j) {
    centred_index_[j] = static_cast<double>(j) - mid;
    centred_index_sq_ += centred_index_[j] * centred_index_[j];
  }
}

namespace {

// Eq. 32-33 for the block's trials from the accumulated sums: J = spread / (P · power),
// spread = sum_j (sum r^2 - (sum r)^2 / P), power = sum_j (sum r / P)^2; unnormalised:
// spread / (P · G). With several bands, the mean of the bands' J.
void write_costs(const Workspace& ws, std::size_t G, std::size_t bands, double P, bool normalise,
                 std::span<double> cost) {
  std::fill(cost.begin(), cost.end(), 0.0);
  for (std::size_t b = 0; b < bands; ++b) {
    const double* sum = ws.sum.data() + b * G * K;
    const double* sumsq = ws.sumsq.data() + b * G * K;
    alignas(64) double spread[K] = {}, power[K] = {};
    for (std::size_t j = 0; j < G; ++j)
      for (int k = 0; k < K; ++k) {
        const double s = sum[j * K + k];
        spread[k] += sumsq[j * K + k] - s * s / P;
        power[k] += s * s / (P * P);
      }
    for (std::size_t k = 0; k < cost.size(); ++k)
      cost[k] += (normalise ? std::max(spread[k], 0.0) / (P * power[k])
                            : std::max(spread[k], 0.0) / (P * static_cast<double>(G))) /
                 static_cast<double>(bands);
  }
}

// Detrend K lanes of a G x K block in place.
void detrend_lanes(double* r, std::size_t g, ProfileDetrend d, const double* t, double tt) {
  alignas(64) double m[K] = {}, s[K] = {};
  for (std::size_t j = 0; j < g; ++j)
    for (int k = 0; k < K; ++k) m[k] += r[j * K + k], s[k] += r[j * K + k] * t[j];
  const double inv_g = 1.0 / static_cast<double>(g);
  for (int k = 0; k < K; ++k) m[k] *= inv_g, s[k] = d == ProfileDetrend::Linear ? s[k] / tt : 0.0;
  for (std::size_t j = 0; j < g; ++j)
    for (int k = 0; k < K; ++k) r[j * K + k] = r[j * K + k] - m[k] - s[k] * t[j];
}

// What is compared of K lanes (FleetObjective::detrend_columns), added to sum and sumsq.
void compare_and_accumulate(double* r, std::size_t g, ProfileDetrend d, const double* t, double tt,
                            std::span<const Biquad> band, std::span<const std::vector<Biquad>> split,
                            std::span<const std::size_t> step, std::size_t trim, double* sum, double* sumsq) {
  detrend_lanes(r, g, d, t, tt);
  if (!band.empty()) {
    std::vector<double> col(g);
    for (int k = 0; k < K; ++k) {
      for (std::size_t j = 0; j < g; ++j) col[j] = r[j * K + k];
      const std::vector<double> y = filtfilt(band, col);
      for (std::size_t j = 0; j < g; ++j) r[j * K + k] = y[j];
    }
  }
  const auto accumulate = [&](const double* x, double* s, double* s2, std::size_t every) {
    for (std::size_t j = trim; j < g - trim; j += every)
      for (int k = 0; k < K; ++k) {
        const double v = x[j * K + k];
        s[j * K + k] += v;
        s2[j * K + k] += v * v;
      }
  };
  if (split.empty()) return accumulate(r, sum, sumsq, 1);
  std::vector<std::vector<double>> cols(K, std::vector<double>(g));
  for (int k = 0; k < K; ++k)
    for (std::size_t j = 0; j < g; ++j) cols[k][j] = r[j * K + k];
  std::vector<double> lanes(g * K);
  for (std::size_t b = 0; b < split.size(); ++b) {
    const auto y = filtfilt_each(split[b], cols);  // the lanes' recursions overlap
    for (int k = 0; k < K; ++k)
      for (std::size_t j = 0; j < g; ++j) lanes[j * K + k] = y[k][j];
    accumulate(lanes.data(), sum + b * g * K, sumsq + b * g * K, step[b]);
  }
}

}  // namespace

template <class Block>
void FleetObjective::run_blocks(std::size_t trials, const Block& block) const {
  const std::size_t blocks = (trials + K - 1) / K;
  unsigned threads = options_.threads ? options_.threads : std::max(1u, std::thread::hardware_concurrency());
  threads = static_cast<unsigned>(std::min<std::size_t>(threads, blocks));
  auto work = [&](unsigned t) {
    Workspace ws(data_->grid_size, band_count());
    // contiguous block ranges per thread
    const std::size_t b0 = blocks * t / threads, b1 = blocks * (t + 1) / threads;
    for (std::size_t b = b0; b < b1; ++b) block(b, ws);
  };
  if (threads <= 1) {
    work(0);
    return;
  }
  std::vector<std::thread> pool;
  std::exception_ptr error;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back([&, t] {
    try {
      work(t);
    } catch (...) {
      error = std::current_exception();
    }
  });
  work(0);
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
}

void FleetObjective::evaluate(std::span<const HalfCarParameters> params, std::span<double> cost) const {
  const FleetData& d = *data_;
  if (d.model != VehicleModel::half_car) throw std::invalid_argument("FleetObjective: fleet is not half-car");
  const std::size_t V = d.vehicle_count(), trials = cost.size(), G = d.grid_size;
  if (params.size() != trials * V) throw std::invalid_argument("FleetObjective::evaluate: params != trials x vehicles");
  const double P = static_cast<double>(d.profile_count());
  run_blocks(trials, [&](std::size_t b, Workspace& ws) {
    const std::size_t t0 = b * K, nt = std::min<std::size_t>(K, trials - t0);
    std::fill(ws.sum.begin(), ws.sum.end(), 0.0);
    std::fill(ws.sumsq.begin(), ws.sumsq.end(), 0.0);
    std::array<HalfCarParameters, K> lanes;
    for (const FleetPassData& p : d.passes) {
      for (std::size_t k = 0; k < K; ++k) lanes[k] = params[(t0 + std::min(k, nt - 1)) * V + p.vehicle];
      LaneCoefficients cf, cr;
      fill_lanes(lanes, true, p.dt_s, d.newmark, cf);
      fill_lanes(lanes, false, p.dt_s, d.newmark, cr);
      half_car_kernel(p.body, d.newmark, cf, cr, p.front_events.data(), p.front_events.data() + p.front_events.size(),
                      p.rear_events.data(), p.rear_events.data() + p.rear_events.size(), ws.front.data(),
                      ws.rear.data());
      for (double* r : {ws.front.data(), ws.rear.data()})
        compare_and_accumulate(r, G, options_.detrend, centred_index_.data(), centred_index_sq_, band_, split_, step_, trim_,
                               ws.sum.data(), ws.sumsq.data());
    }
    write_costs(ws, G, band_count(), P, options_.normalise, cost.subspan(t0, nt));
  });
}

void FleetObjective::evaluate(std::span<const double> m_over_k, std::span<double> cost) const {
  const FleetData& d = *data_;
  if (d.model != VehicleModel::sprung_mass) throw std::invalid_argument("FleetObjective: fleet is not sprung-mass");
  const std::size_t V = d.vehicle_count(), trials = cost.size(), G = d.grid_size;
  if (m_over_k.size() != trials * V)
    throw std::invalid_argument("FleetObjective::evaluate: m_over_k != trials x vehicles");
  const double P = static_cast<double>(d.profile_count());
  run_blocks(trials, [&](std::size_t b, Workspace& ws) {
    const std::size_t t0 = b * K, nt = std::min<std::size_t>(K, trials - t0);
    std::fill(ws.sum.begin(), ws.sum.end(), 0.0);
    std::fill(ws.sumsq.begin(), ws.sumsq.end(), 0.0);
    alignas(64) double c[K];
    for (const FleetPassData& p : d.passes) {
      for (std::size_t k = 0; k < K; ++k) c[k] = m_over_k[(t0 + std::min(k, nt - 1)) * V + p.vehicle];
      const double* x = p.x_grid_m.data();
      const double* a = p.a_grid_mps2.data();
      double* r = ws.front.data();
      for (std::size_t j = 0; j < G; ++j)
        for (int k = 0; k < K; ++k) r[j * K + k] = x[j] + c[k] * a[j];  // Eq. 16
      compare_and_accumulate(r, G, options_.detrend, centred_index_.data(), centred_index_sq_, band_, split_, step_, trim_,
                             ws.sum.data(), ws.sumsq.data());
    }
    write_costs(ws, G, band_count(), P, options_.normalise, cost.subspan(t0, nt));
  });
}

double FleetObjective::operator()(std::span<const HalfCarParameters> v) const {
  double c = 0;
  evaluate(v, std::span<double>(&c, 1));
  return c;
}

double FleetObjective::operator()(std::span<const double> v) const {
  double c = 0;
  evaluate(v, std::span<double>(&c, 1));
  return c;
}

Eigen::MatrixXd FleetObjective::profiles(std::span<const HalfCarParameters> v) const {
  const FleetData& d = *data_;
  if (d.model != VehicleModel::half_car || v.size() != d.vehicle_count())
    throw std::invalid_argument("FleetObjective::profiles: need one HalfCarParameters per vehicle");
  const std::size_t G = d.grid_size;
  Eigen::MatrixXd out(G, d.profile_count());
  std::vector<double> f(G * K), r(G * K);
  for (std::size_t pi = 0; pi < d.passes.size(); ++pi) {
    const FleetPassData& p = d.passes[pi];
    const HalfCarParameters lane[1] = {v[p.vehicle]};
    LaneCoefficients cf, cr;
    fill_lanes(lane, true, p.dt_s, d.newmark, cf);
    fill_lanes(lane, false, p.dt_s, d.newmark, cr);
    half_car_kernel(p.body, d.newmark, cf, cr, p.front_events.data(), p.front_events.data() + p.front_events.size(),
                    p.rear_events.data(), p.rear_events.data() + p.rear_events.size(), f.data(), r.data());
    for (std::size_t j = 0; j < G; ++j) out(j, 2 * pi) = f[j * K], out(j, 2 * pi + 1) = r[j * K];
  }
  return out;
}

void FleetObjective::pass_profiles(std::size_t pass, std::span<const HalfCarParameters> lanes, double* front,
                                   double* rear) const {
  const FleetData& d = *data_;
  if (d.model != VehicleModel::half_car || pass >= d.passes.size() || lanes.empty() || lanes.size() > K)
    throw std::invalid_argument("FleetObjective::pass_profiles: half-car pass and 1..kLanes parameter sets needed");
  const FleetPassData& p = d.passes[pass];
  LaneCoefficients cf, cr;
  fill_lanes(lanes, true, p.dt_s, d.newmark, cf);
  fill_lanes(lanes, false, p.dt_s, d.newmark, cr);
  half_car_kernel(p.body, d.newmark, cf, cr, p.front_events.data(), p.front_events.data() + p.front_events.size(),
                  p.rear_events.data(), p.rear_events.data() + p.rear_events.size(), front, rear);
}

Eigen::MatrixXd FleetObjective::profiles(std::span<const double> m_over_k) const {
  const FleetData& d = *data_;
  if (d.model != VehicleModel::sprung_mass || m_over_k.size() != d.vehicle_count())
    throw std::invalid_argument("FleetObjective::profiles: need one m/k per vehicle");
  Eigen::MatrixXd out(d.grid_size, d.profile_count());
  for (std::size_t pi = 0; pi < d.passes.size(); ++pi) {
    const FleetPassData& p = d.passes[pi];
    for (std::size_t j = 0; j < d.grid_size; ++j) out(j, pi) = p.x_grid_m[j] + m_over_k[p.vehicle] * p.a_grid_mps2[j];
  }
  return out;
}

void FleetObjective::detrend_columns(Eigen::MatrixXd& r) const {
  if (static_cast<std::size_t>(r.rows()) != centred_index_.size())
    throw std::invalid_argument("FleetObjective: profiles are not on the fleet grid");
  const Eigen::Map<const Eigen::VectorXd> t(centred_index_.data(), r.rows());
  for (Eigen::Index p = 0; p < r.cols(); ++p) {
    const double m = r.col(p).mean();
    const double s = options_.detrend == ProfileDetrend::Linear ? r.col(p).dot(t) / centred_index_sq_ : 0.0;
    r.col(p) = (r.col(p).array() - m - s * t.array()).matrix();
  }
  if (band_.empty() && trim_ == 0) return;
  const auto trim = static_cast<Eigen::Index>(trim_);
  if (!band_.empty()) {  // filtfilt_each: filtfilt's values, the columns' recursions overlapped
    std::vector<std::vector<double>> cols(static_cast<std::size_t>(r.cols()));
    for (Eigen::Index p = 0; p < r.cols(); ++p)
      cols[static_cast<std::size_t>(p)].assign(r.col(p).data(), r.col(p).data() + r.rows());
    const auto y = filtfilt_each(band_, cols);
    for (Eigen::Index p = 0; p < r.cols(); ++p)
      r.col(p) = Eigen::Map<const Eigen::VectorXd>(y[static_cast<std::size_t>(p)].data(), r.rows());
  }
  if (!split_.empty()) return;  // compared_band leaves the ends out after its own filter
  for (Eigen::Index p = 0; p < r.cols(); ++p) {
    r.col(p).head(trim).setZero();
    r.col(p).tail(trim).setZero();
  }
}

Eigen::MatrixXd FleetObjective::compared_band(const Eigen::MatrixXd& r, std::size_t b) const {
  if (split_.empty()) return r;
  if (b >= split_.size()) throw std::invalid_argument("FleetObjective::compared_band: no such band");
  const auto G = static_cast<std::size_t>(r.rows()), step = step_[b];
  const std::size_t n = (G - 2 * trim_ + step - 1) / step;  // j = trim, trim + step, ... < G - trim
  Eigen::MatrixXd out(static_cast<Eigen::Index>(n), r.cols());
  std::vector<std::vector<double>> cols(static_cast<std::size_t>(r.cols()));
  for (Eigen::Index p = 0; p < r.cols(); ++p) cols[static_cast<std::size_t>(p)].assign(r.col(p).data(), r.col(p).data() + G);
  const auto y = filtfilt_each(split_[b], cols);  // the columns' recursions overlap
  for (Eigen::Index p = 0; p < r.cols(); ++p)
    for (std::size_t i = 0; i < n; ++i) out(static_cast<Eigen::Index>(i), p) = y[static_cast<std::size_t>(p)][trim_ + i * step];
  return out;
}

double FleetObjective::cost_of_profiles(Eigen::MatrixXd r) const {
  const auto G = r.rows(), P = r.cols();
  detrend_columns(r);
  const auto B = static_cast<double>(band_count());
  double cost = 0.0;
  for (std::size_t b = 0; b < band_count(); ++b) {
    const Eigen::MatrixXd rb = compared_band(r, b);
    const Eigen::VectorXd mean = rb.rowwise().mean();
    const double spread = (rb.colwise() - mean).squaredNorm();
    cost += (options_.normalise ? spread / (static_cast<double>(P) * mean.squaredNorm())
                                : spread / static_cast<double>(P * G)) / B;
  }
  return cost;
}

}  // namespace roadfleet
