#pragma once
// A minimal SVG line plot: series of (x, y) lines, shaded bands, axes with "nice" ticks
// (1, 2, 5 x 10^k steps) and labels. NaN points break a line.
#include <span>
#include <string>
#include <vector>

namespace roadfleet {

struct SvgSeries {
  std::vector<double> x, y;
  std::string colour = "#1f77b4";
  double width_px = 1.0;
  double opacity = 1.0;
  std::string label;  ///< legend entry; empty: not in the legend
};

struct SvgBand {
  std::vector<double> x, lower, upper;
  std::string colour = "#1f77b4";
  double opacity = 0.2;
  std::string label;
};

struct SvgPlot {
  std::string title, x_label, y_label;
  double width_px = 900, height_px = 420;
  std::vector<SvgBand> bands;     ///< drawn first
  std::vector<SvgSeries> series;  ///< in order (last on top)
};

/// Tick positions covering [lo, hi] with about `target` intervals of 1, 2 or 5 x 10^k.
std::vector<double> nice_ticks(double lo, double hi, int target = 6);

std::string render_svg(const SvgPlot& plot);

}  // namespace roadfleet
