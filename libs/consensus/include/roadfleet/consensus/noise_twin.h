#pragma once
// The passes' sensor noise on its own: the noise twin of a fleet's passes.
//
// The inverse is linear in the measured signals for any trial parameters (band limit, body
// integration, detrend and the axle recursion of Eq. 23-31 are all linear), so a trial's
// profile of a pass is the profile of the road plus the profile of the pass's sensor noise
// n_p, through the trial's own noise gain. The spread of Eq. 33 therefore holds the noise's
// spread, sum_p |n_p(theta) - mean n(theta)|^2, and a search that minimises it prefers
// parameters that damp the short wavelengths where the inverse amplifies the noise, and the
// IRI comes out low (docs/decisions.md D32).
//
// The twin of a pass keeps its chainage, speed and wheelbase and replaces each measured
// signal by white Gaussian noise of the density of that signal's own noise floor
// (inverse/noise_floor.h: the top of the sampled band, where the body does not respond to
// the road). Its trial profiles are what the trial makes of that much noise; their spread
// is an estimate of the noise's share of the data's spread (an independent realisation:
// unbiased, with a relative error of about 1 / sqrt(grid points x profiles)), which the
// half-car search subtracts (ConsensusOptions::subtract_noise_spread, consensus.h).
// Noise-free signals give a twin of zeros. The realisation is fixed by the seed and each
// pass's own content (its vehicle, length, first and last samples), not by its place in the
// list: the fleet-solver and fleetctl hand a section's passes over in different orders, and
// the twins must not differ with it (D44 takes them out of the published profile).
#include <cstdint>
#include <span>
#include <vector>

#include "roadfleet/consensus/fleet_data.h"

namespace roadfleet {

/// The twin of each pass, as above. Signals shorter than 256 samples (no noise floor can
/// be read) get zeros.
std::vector<FleetPassInput> noise_twin_passes(std::span<const FleetPassInput> passes, std::uint64_t seed = 1);

}  // namespace roadfleet
