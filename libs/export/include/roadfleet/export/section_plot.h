#pragma once
// The plot of one section (docs/formats.md "Offline solve": consensus, individual passes,
// spread), the same for `fleetctl solve` and `fleetctl export`: elevation in mm against
// road chainage; the consensus +- spread_m as a band, each pass's aligned profile in grey
// (when the source has them), the consensus on top. Title: section id, IRI, ISO 8608
// class, passes, vehicles and the status when known.
#include <string>

#include "roadfleet/export/section_export.h"

namespace roadfleet {

/// The SVG document (svg_plot.h). Throws std::invalid_argument naming the section if it
/// has no profile.
std::string section_plot_svg(const SectionExport& section);

}  // namespace roadfleet
