#pragma once
// Which of a section's passes a solve uses (docs/decisions.md D20, D24). DDS- and DB-free:
// SolverCore applies it to the segment headers it keeps (pass, vehicle, model; no samples)
// and then reads the chosen segments' samples from the state DB.
//
//  1. The window (D20): passes that started within window_days before the section's
//     newest (start time from the pass id `<vehicle_id>@<start_utc>`; a pass whose start
//     does not parse is kept; window_days <= 0: all).
//  2. The cap (D24): at most max_passes (0: no cap), taken newest first one per vehicle in
//     turn (every vehicle's newest pass, then every vehicle's second newest, ...), so that
//     a capped solve keeps as many distinct vehicles as the section has, and its newest data.
// The result keeps the segments' original (arrival) order.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "roadfleet/pipeline/pass_segment.h"

namespace roadfleet::services {

/// Start of a pass from its id `<vehicle_id>@<start_utc>`; nullopt if it does not parse.
std::optional<std::int64_t> pass_start_ns(const std::string& pass_id);

/// Step 1 only: the segments within the window (what the solver keeps in memory).
std::vector<PassSegment> within_window(std::vector<PassSegment> segments, double window_days);

/// Steps 1 and 2: the segments a solve uses.
std::vector<PassSegment> select_section_passes(std::vector<PassSegment> segments, double window_days,
                                               std::size_t max_passes);

}  // namespace roadfleet::services
