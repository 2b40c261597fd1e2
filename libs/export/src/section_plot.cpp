#include "roadfleet/export/section_plot.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "roadfleet/export/svg_plot.h"

namespace roadfleet {

namespace {

constexpr const char* kConsensusColour = "#d62728";
constexpr const char* kPassColour = "#7f7f7f";

std::vector<double> to_mm(const std::vector<double>& m) {
  std::vector<double> mm(m.size());
  for (std::size_t i = 0; i < m.size(); ++i) mm[i] = 1000 * m[i];
  return mm;
}

std::string title_of(const SectionExport& s) {
  char iri[32] = "-";
  if (std::isfinite(s.iri_m_per_km)) std::snprintf(iri, sizeof iri, "%.2f", s.iri_m_per_km);
  std::string t = s.section_id + "  IRI " + iri + " m/km  class " + (s.iso8608_class.empty() ? "-" : s.iso8608_class) +
                  "  " + std::to_string(s.n_passes) + " passes, " + std::to_string(s.n_vehicles) + " vehicles";
  if (!s.status.empty()) t += " (" + s.status + ")";
  return t;
}

}  // namespace

std::string section_plot_svg(const SectionExport& s) {
  if (!s.has_profile()) throw std::invalid_argument("section_plot_svg: section " + s.section_id + " has no profile");
  SvgPlot plot;
  plot.title = title_of(s);
  plot.x_label = "chainage (m)";
  plot.y_label = "elevation (mm)";
  if (s.spread_m.size() == s.elevation_m.size()) {
    SvgBand b;
    b.x = s.chainage_m;
    for (std::size_t i = 0; i < s.elevation_m.size(); ++i) {
      b.lower.push_back(1000 * (s.elevation_m[i] - s.spread_m[i]));
      b.upper.push_back(1000 * (s.elevation_m[i] + s.spread_m[i]));
    }
    b.colour = kConsensusColour;
    b.opacity = 0.2;
    b.label = "consensus +- spread";
    plot.bands.push_back(std::move(b));
  }
  for (std::size_t p = 0; p < s.pass_profiles_m.size(); ++p) {
    SvgSeries line;
    line.x = s.chainage_m;
    line.y = to_mm(s.pass_profiles_m[p]);
    line.colour = kPassColour;
    line.opacity = 0.45;
    line.width_px = 0.7;
    if (p == 0) line.label = "passes (aligned)";
    plot.series.push_back(std::move(line));
  }
  SvgSeries consensus;
  consensus.x = s.chainage_m;
  consensus.y = to_mm(s.elevation_m);
  consensus.colour = kConsensusColour;
  consensus.width_px = 1.6;
  consensus.label = "consensus";
  plot.series.push_back(std::move(consensus));
  return render_svg(plot);
}

}  // namespace roadfleet
