#include "roadfleet/export/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace roadfleet {

std::vector<double> nice_ticks(double lo, double hi, int target) {
  std::vector<double> t;
  if (!(std::isfinite(lo) && std::isfinite(hi)) || target < 1) return t;
  if (hi < lo) std::swap(lo, hi);
  if (hi == lo) {
    t.push_back(lo);
    return t;
  }
  const double raw = (hi - lo) / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + 1e-9 * step; v += step)
    t.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
  return t;
}

namespace {

std::string esc(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '&') o += "&amp;";
    else if (c == '"') o += "&quot;";
    else o += c;
  }
  return o;
}

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}

std::string tick_label(double v, double step) {
  char b[32];
  const int dec = step >= 1 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  std::snprintf(b, sizeof b, "%.*f", std::min(dec, 6), v);
  return b;
}

}  // namespace

std::string render_svg(const SvgPlot& plot) {
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  const auto take = [&](const std::vector<double>& xs, const std::vector<double>& ys) {
    for (std::size_t i = 0; i < std::min(xs.size(), ys.size()); ++i)
      if (std::isfinite(xs[i]) && std::isfinite(ys[i])) {
        x0 = std::min(x0, xs[i]);
        x1 = std::max(x1, xs[i]);
        y0 = std::min(y0, ys[i]);
        y1 = std::max(y1, ys[i]);
      }
  };
  for (const auto& s : plot.series) take(s.x, s.y);
  for (const auto& b : plot.bands) {
    take(b.x, b.lower);
    take(b.x, b.upper);
  }
  if (!(x1 > x0)) { x0 = 0; x1 = 1; }
  if (!(y1 > y0)) { y0 -= 1; y1 += 1; }
  const double ypad = 0.05 * (y1 - y0);
  y0 -= ypad;
  y1 += ypad;
  const double W = plot.width_px, H = plot.height_px, L = 80, R = 20, T = 40, B = 55;
  const auto px = [&](double x) { return L + (x - x0) / (x1 - x0) * (W - L - R); };
  const auto py = [&](double y) { return H - B - (y - y0) / (y1 - y0) * (H - T - B); };
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H << "\" viewBox=\"0 0 " << W
    << ' ' << H << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  o << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  o << "<text x=\"" << W / 2 << "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">" << esc(plot.title) << "</text>\n";
  // grid and ticks
  const auto xt = nice_ticks(x0, x1, 8), yt = nice_ticks(y0, y1, 6);
  const double xs = xt.size() > 1 ? xt[1] - xt[0] : 1, ys = yt.size() > 1 ? yt[1] - yt[0] : 1;
  for (double v : xt) {
    o << "<line x1=\"" << num(px(v)) << "\" y1=\"" << num(T) << "\" x2=\"" << num(px(v)) << "\" y2=\"" << num(H - B)
      << "\" stroke=\"#e0e0e0\"/>\n";
    o << "<text x=\"" << num(px(v)) << "\" y=\"" << num(H - B + 16) << "\" text-anchor=\"middle\">" << tick_label(v, xs)
      << "</text>\n";
  }
  for (double v : yt) {
    o << "<line x1=\"" << num(L) << "\" y1=\"" << num(py(v)) << "\" x2=\"" << num(W - R) << "\" y2=\"" << num(py(v))
      << "\" stroke=\"#e0e0e0\"/>\n";
    o << "<text x=\"" << num(L - 6) << "\" y=\"" << num(py(v) + 4) << "\" text-anchor=\"end\">" << tick_label(v, ys)
      << "</text>\n";
  }
  o << "<rect x=\"" << L << "\" y=\"" << T << "\" width=\"" << W - L - R << "\" height=\"" << H - T - B
    << "\" fill=\"none\" stroke=\"black\"/>\n";
  o << "<text x=\"" << (L + W - R) / 2 << "\" y=\"" << H - 12 << "\" text-anchor=\"middle\">" << esc(plot.x_label)
    << "</text>\n";
  o << "<text transform=\"translate(18," << (T + H - B) / 2 << ") rotate(-90)\" text-anchor=\"middle\">"
    << esc(plot.y_label) << "</text>\n";
  for (const auto& b : plot.bands) {
    std::ostringstream up, down;
    std::size_t n = std::min({b.x.size(), b.lower.size(), b.upper.size()});
    bool any = false;
    for (std::size_t i = 0; i < n; ++i)
      if (std::isfinite(b.upper[i]) && std::isfinite(b.lower[i])) {
        up << (any ? " L" : "M") << num(px(b.x[i])) << ',' << num(py(b.upper[i]));
        any = true;
      }
    for (std::size_t i = n; i-- > 0;)
      if (std::isfinite(b.upper[i]) && std::isfinite(b.lower[i]))
        down << " L" << num(px(b.x[i])) << ',' << num(py(b.lower[i]));
    if (any)
      o << "<path d=\"" << up.str() << down.str() << " Z\" fill=\"" << b.colour << "\" fill-opacity=\"" << b.opacity
        << "\" stroke=\"none\"/>\n";
  }
  for (const auto& s : plot.series) {
    std::ostringstream d;
    bool pen = false;
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (!(std::isfinite(s.x[i]) && std::isfinite(s.y[i]))) {
        pen = false;
        continue;
      }
      d << (pen ? " L" : " M") << num(px(s.x[i])) << ',' << num(py(s.y[i]));
      pen = true;
    }
    o << "<path d=\"" << d.str() << "\" fill=\"none\" stroke=\"" << s.colour << "\" stroke-width=\"" << s.width_px
      << "\" stroke-opacity=\"" << s.opacity << "\"/>\n";
  }
  // legend
  double ly = T + 14;
  const auto legend = [&](const std::string& label, const std::string& colour, double opacity, bool box) {
    if (label.empty()) return;
    if (box)
      o << "<rect x=\"" << W - R - 170 << "\" y=\"" << ly - 8 << "\" width=\"20\" height=\"10\" fill=\"" << colour
        << "\" fill-opacity=\"" << opacity << "\"/>\n";
    else
      o << "<line x1=\"" << W - R - 170 << "\" y1=\"" << ly - 3 << "\" x2=\"" << W - R - 150 << "\" y2=\"" << ly - 3
        << "\" stroke=\"" << colour << "\" stroke-width=\"2\" stroke-opacity=\"" << opacity << "\"/>\n";
    o << "<text x=\"" << W - R - 144 << "\" y=\"" << ly << "\">" << esc(label) << "</text>\n";
    ly += 16;
  };
  for (const auto& b : plot.bands) legend(b.label, b.colour, b.opacity, true);
  for (const auto& s : plot.series) legend(s.label, s.colour, std::max(0.6, s.opacity), false);
  o << "</svg>\n";
  return o.str();
}

}  // namespace roadfleet
