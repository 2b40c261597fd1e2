#pragma once
// Map matching of a pass to the road network: GPS fixes are projected onto the roads,
// the direction of travel is taken from the chainage progression of the accepted fixes,
// and every sample gets a chainage from the speed-integrated distance fitted to the
// fixes, so metres of GPS error average out.
//
// Model for one matched span (samples i of one road):
//   chainage_i = a + b · s_i,  s = distance_from_speed(pass)  (trapezoid of fix speeds)
// b = +1 (forward) / -1 (reverse) by default; with fit_speed_scale b is fitted too
// (speed scale error). a (and b) by least squares over the accepted fixes, iterating:
// residuals beyond outlier_sigmas · sigma are dropped, refit, until the inlier set is
// stable; sigma = max(1.4826·MAD, min_sigma_m) at first, then max(RMS of the current
// inliers, min_sigma_m). Fixes whose lateral distance deviates from the median lateral
// by more than lateral_outlier_sigmas · max(1.4826·MAD, min_sigma_m) are dropped too
// (vehicle leaving the road, multipath). Then each fix is re-assigned to the projection
// candidate nearest to the fitted chainage (roads that pass near themselves) and the
// fit is repeated.
//
// The speeds' errors integrate to a random walk that a constant offset cannot follow
// (about 0.1 m per fix at 0.1 m/s, 1 m over a minute), so the inlier residuals
// y_k = c_k - (a + b s_k) are then smoothed as a random walk in white noise
// (signal/random_walk_smoother.h): step variance from speed_error_mps and the fix
// times (trapezoid rule), the fixes' own along-road variance r estimated from the
// residuals as the white-noise equivalent of an AR(1) error (GNSS errors are correlated
// over 10-60 s: r is their spectral density at zero frequency, from the consecutive
// differences and the total variance; for white errors simply their variance), so a
// correlated error is averaged out, not followed. The smoothed residual is interpolated linearly
// between fixes and added: chainage_i = a + b s_i + d(i). With 3 m GPS at 1 Hz the
// smoother changes little (r/step ~ 40^2 fixes: nearly a constant); with 0.3 m it removes
// most of the wander (RTK, 10 Hz or dual-frequency receivers).
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "roadfleet/geo/road_network.h"
#include "roadfleet/passfile/pass.h"

namespace roadfleet {

/// A point projected onto one road.
struct RoadProjection {
  std::size_t road_index = 0;  ///< into RoadNetwork::roads()
  std::size_t segment = 0;     ///< vertices segment, segment+1
  double chainage_m = 0.0;     ///< road chainage of the foot point
  double lateral_m = 0.0;      ///< signed distance, + left of the vertex-order direction
  double heading_deg = 0.0;    ///< road azimuth at the foot point in vertex order, clockwise from north, [0, 360)
};

/// Precomputed planar forms of the roads: each road in GeographicLib::LocalCartesian
/// at its first vertex (distance distortion ~ (d/6371 km)² / 2, 1e-6 at 9 km). Within
/// a segment the foot point's fraction is planar; chainage interpolates the geodesic
/// vertex chainage.
class NetworkProjector {
 public:
  explicit NetworkProjector(const RoadNetwork& net);
  const RoadNetwork& network() const { return *net_; }

  /// Nearest point of road `road_index` (no distance limit).
  RoadProjection project(std::size_t road_index, GeoPoint p) const;
  /// Distinct candidate foot points on one road within max_lateral_m (local minima of
  /// distance; candidates closer than 2·max_lateral_m in chainage are merged into the
  /// nearest one), nearest first.
  std::vector<RoadProjection> candidates(std::size_t road_index, GeoPoint p, double max_lateral_m) const;
  /// Nearest road within max_lateral_m, if any.
  std::optional<RoadProjection> nearest(GeoPoint p, double max_lateral_m) const;

 private:
  struct PlanarRoad;
  const RoadNetwork* net_;
  std::vector<PlanarRoad> roads_;

 public:
  ~NetworkProjector();
  NetworkProjector(const NetworkProjector&) = delete;
  NetworkProjector& operator=(const NetworkProjector&) = delete;
};
// Note: NetworkProjector keeps a pointer to `net`, which must outlive it.

struct MapMatchingOptions {
  double max_lateral_m = 15.0;     ///< fixes farther from every road are rejected
  std::size_t min_fixes = 5;       ///< fewer accepted fixes: no span
  double min_progress_m = 20.0;    ///< less travelled distance within the run: no span
  /// A run of fixes on one road ends when this many consecutive fixes are rejected
  /// (vehicle left the road); fewer are tolerated as GPS outliers.
  std::size_t off_road_fixes_to_split = 3;
  double outlier_sigmas = 3.0;          ///< along-road residuals
  double lateral_outlier_sigmas = 4.0;  ///< lateral distance about its median
  double min_sigma_m = 0.5;        ///< floor of the robust sigma used for rejection
  /// Std of each fix's speed (white); 0: no smoothing, the constant-offset fit alone.
  double speed_error_mps = 0.1;
  bool fit_speed_scale = false;    ///< fit b instead of b = ±1
  double max_speed_scale_error = 0.1;  ///< |b| outside 1 ± this: fall back to b = ±1
};

/// Samples [first_sample, last_sample] of a pass matched to one road.
struct MatchedSpan {
  std::string road_id;
  std::size_t road_index = 0;
  bool forward = true;               ///< chainage increases with time
  std::size_t first_sample = 0;
  std::size_t last_sample = 0;       ///< inclusive
  std::vector<double> chainage_m;    ///< per sample of the span, monotonic, inside [0, road length]
  double offset_m = 0.0;             ///< a of the model
  double speed_scale = 1.0;          ///< |b| (1 unless fit_speed_scale)
  double residual_rms_m = 0.0;       ///< along-road residual of the inlier fixes about the chainage
  double lateral_rms_m = 0.0;        ///< lateral distance of the inlier fixes
  std::size_t fixes_used = 0;
  std::size_t fixes_rejected = 0;    ///< fixes inside the run's time range not used (off road or outliers)
  /// Through a junction (continue_through_junctions): the first lead_in_samples /
  /// last run_out_samples of the span were driven on the neighbouring road; their
  /// chainage continues this road's below 0 / above its length. 0 from match_pass.
  std::size_t lead_in_samples = 0;
  std::size_t run_out_samples = 0;

  std::size_t sample_count() const { return last_sample - first_sample + 1; }
  TravelDirection direction() const { return forward ? TravelDirection::forward : TravelDirection::reverse; }
};

/// Spans of the pass, in time order, non-overlapping. Fixes are assigned to roads in
/// time order with hysteresis: a fix stays on the current road while it is within
/// max_lateral_m of it; otherwise it goes to the nearest road within max_lateral_m
/// (starting a new run) or is rejected. A span runs from its first to its last
/// inlier fix; it extends to the first/last sample of the pass when every fix before
/// (after) it belongs to the same run (recording started/ended on the road), then it
/// is trimmed to road chainage [0, length]. Samples outside every span are not matched. Throws
/// std::invalid_argument if the pass has no fix.
std::vector<MatchedSpan> match_pass(const NetworkProjector& projector, const Pass& pass,
                                    const MapMatchingOptions& options = {});
std::vector<MatchedSpan> match_pass(const RoadNetwork& net, const Pass& pass, const MapMatchingOptions& options = {});

/// Roads whose ends meet, as a pass drives from one onto the next.
struct JunctionOptions {
  double tolerance_m = 5.0;       ///< road ends closer than this are one junction
  /// How far a span is continued beyond its road's end onto the next road (and back
  /// before its start); enough for a section's margins, settling and the rear axle. 0: off.
  double continuation_m = 60.0;
};

/// Spans continued through junctions. Map matching ends each span at its last fix on its
/// road, so without this the section after a junction misses its margins, settling and
/// rear axle in every pass and the section before it its last metres. For consecutive
/// spans A, B of the pass where A leaves its road at the end it drives towards and B
/// enters its road at an end within tolerance_m of it (a junction), A is continued by
/// up to continuation_m past its end (chainage eA + sA·d, d the distance driven past the
/// junction) and B back before its entry (eB - sB·d), so the profile under the vehicle
/// stays one continuous record across the junction. Between A's last and B's first
/// sample the chainage follows the speed-integrated distance, scaled so that both spans'
/// junction points agree; if the two spans' junction points disagree by more than
/// max(10 m, 25 % of the distance between them), they are not joined. The result
/// overlaps where continued (lead_in_samples / run_out_samples say by how much).
std::vector<MatchedSpan> continue_through_junctions(const RoadNetwork& net, const Pass& pass,
                                                    const std::vector<MatchedSpan>& spans,
                                                    const JunctionOptions& options = {});

/// Per-sample flag: true where some span covers the sample.
std::vector<bool> matched_samples(const std::vector<MatchedSpan>& spans, std::size_t sample_count);

}  // namespace roadfleet
