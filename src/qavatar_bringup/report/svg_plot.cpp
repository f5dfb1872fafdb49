#include "report/svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace qavatar_bringup::report {

const char* palette_color(size_t i) {
  static const char* const kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd",
                                         "#ff7f0e", "#8c564b", "#e377c2", "#17becf"};
  return kPalette[i % (sizeof(kPalette) / sizeof(kPalette[0]))];
}

namespace {

constexpr double kLeft = 70, kRight = 330, kTop = 34, kBottom = 50;  // margins, px

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.1f", v);
  return buf;
}

std::string tick_label(double v) {
  char buf[32];
  if (v != 0.0 && (std::fabs(v) >= 1e5 || std::fabs(v) < 1e-2)) {
    std::snprintf(buf, sizeof(buf), "%.0e", v);
  } else if (std::fabs(v) >= 1000 && std::fmod(v, 1000.0) == 0.0) {
    std::snprintf(buf, sizeof(buf), "%gk", v / 1000.0);
  } else {
    std::snprintf(buf, sizeof(buf), "%g", v);
  }
  return buf;
}

// Ticks at 1, 2 or 5 x 10^k covering [lo, hi] with about `target` intervals.
std::vector<double> nice_ticks(double& lo, double& hi, int target) {
  if (!(hi > lo)) {
    const double pad = std::max(1.0, std::fabs(lo) * 0.1);
    lo -= pad;
    hi += pad;
  }
  const double raw = (hi - lo) / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10 * mag;
  for (double m : {1.0, 2.0, 5.0}) {
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  }
  lo = std::floor(lo / step) * step;
  hi = std::ceil(hi / step) * step;
  std::vector<double> ticks;
  for (double t = lo; t <= hi + step * 1e-9; t += step)
    ticks.push_back(std::fabs(t) < step * 1e-9 ? 0 : t);
  return ticks;
}

struct Axes {
  double x0, x1, y0, y1;  // data range
  bool log_y;
  double w, h;  // plot area, px
  double px(double x) const { return kLeft + (x - x0) / (x1 - x0) * w; }
  double py(double y) const {
    const double f = log_y ? (std::log10(y) - std::log10(y0)) / (std::log10(y1) - std::log10(y0))
                           : (y - y0) / (y1 - y0);
    return kTop + (1.0 - f) * h;
  }
  bool valid(double y) const { return std::isfinite(y) && (!log_y || y > 0); }
};

}  // namespace

namespace {

// The axes and their ticks.
struct PlotFrame {
  Axes ax;
  std::vector<double> xticks, yticks;
};

// The data range over every series, band and reference line (steps from 0, widened to the
// ticks; a log axis in whole decades), the plot area and the ticks.
PlotFrame frame_of(const PlotSpec& spec) {
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  auto take_y = [&](double y) {
    if (std::isfinite(y) && (!spec.log_y || y > 0)) {
      y0 = std::min(y0, y);
      y1 = std::max(y1, y);
    }
  };
  auto take_x = [&](double x) {
    x0 = std::min(x0, x);
    x1 = std::max(x1, x);
  };
  for (const auto& s : spec.series) {
    for (size_t i = 0; i < s.x.size(); ++i) take_x(s.x[i]), take_y(s.y[i]);
  }
  for (const auto& b : spec.bands) {
    for (size_t i = 0; i < b.x.size(); ++i) take_x(b.x[i]), take_y(b.lo[i]), take_y(b.hi[i]);
  }
  for (const auto& r : spec.references) take_y(r.y);
  if (!std::isfinite(x0)) x0 = 0, x1 = 1;
  if (!std::isfinite(y0)) y0 = spec.log_y ? 0.1 : 0, y1 = spec.log_y ? 10 : 1;

  const double w = spec.width_px - kLeft - kRight, h = spec.height_px - kTop - kBottom;
  x0 = std::min(x0, 0.0);  // steps start at 0
  PlotFrame f;
  f.xticks = nice_ticks(x0, x1, 8);  // (widens the range to the ticks)
  if (spec.log_y) {                  // whole decades
    y0 = std::pow(10.0, std::floor(std::log10(y0)));
    y1 = std::pow(10.0, std::ceil(std::log10(y1)));
    if (y1 <= y0) y1 = y0 * 10;
    for (double t = y0; t <= y1 * 1.0001; t *= 10) f.yticks.push_back(t);
  } else {
    f.yticks = nice_ticks(y0, y1, 6);
  }
  f.ax = {x0, x1, y0, y1, spec.log_y, w, h};
  return f;
}

// The title, the grid with its tick labels, the frame and the axis labels.
void draw_frame(std::ostringstream& o, const PlotSpec& spec, const PlotFrame& f) {
  const Axes& ax = f.ax;
  const double w = ax.w, h = ax.h;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << spec.width_px << "\" height=\""
    << spec.height_px << "\" viewBox=\"0 0 " << spec.width_px << " " << spec.height_px
    << "\" font-family=\"sans-serif\" font-size=\"12\" role=\"img\">\n";
  o << "<title>" << escape_xml(spec.title) << "</title>\n";
  o << "<rect x=\"0\" y=\"0\" width=\"" << spec.width_px << "\" height=\"" << spec.height_px
    << "\" fill=\"#ffffff\"/>\n";
  o << "<text x=\"" << kLeft << "\" y=\"20\" font-size=\"14\" font-weight=\"bold\">"
    << escape_xml(spec.title) << "</text>\n";
  // Grid and tick labels.
  for (double t : f.xticks) {
    o << "<line x1=\"" << num(ax.px(t)) << "\" y1=\"" << kTop << "\" x2=\"" << num(ax.px(t))
      << "\" y2=\"" << num(kTop + h) << "\" stroke=\"#e4e4e4\"/>\n";
    o << "<text x=\"" << num(ax.px(t)) << "\" y=\"" << num(kTop + h + 16)
      << "\" text-anchor=\"middle\">" << tick_label(t) << "</text>\n";
  }
  for (double t : f.yticks) {
    o << "<line x1=\"" << kLeft << "\" y1=\"" << num(ax.py(t)) << "\" x2=\"" << num(kLeft + w)
      << "\" y2=\"" << num(ax.py(t)) << "\" stroke=\"#e4e4e4\"/>\n";
    o << "<text x=\"" << kLeft - 6 << "\" y=\"" << num(ax.py(t) + 4) << "\" text-anchor=\"end\">"
      << tick_label(t) << "</text>\n";
  }
  o << "<rect x=\"" << kLeft << "\" y=\"" << kTop << "\" width=\"" << num(w) << "\" height=\""
    << num(h) << "\" fill=\"none\" stroke=\"#555555\"/>\n";
  o << "<text x=\"" << num(kLeft + w / 2) << "\" y=\"" << spec.height_px - 12
    << "\" text-anchor=\"middle\">" << escape_xml(spec.x_label) << "</text>\n";
  o << "<text transform=\"translate(16," << num(kTop + h / 2)
    << ") rotate(-90)\" text-anchor=\"middle\">" << escape_xml(spec.y_label) << "</text>\n";
}

// The bands (one polygon per stretch of valid points), the reference lines and the series.
void draw_data(std::ostringstream& o, const PlotSpec& spec, const Axes& ax) {
  const double w = ax.w;
  for (const auto& b : spec.bands) {
    // One polygon per stretch of consecutive valid points (a gap splits the band).
    size_t i = 0;
    while (i < b.x.size()) {
      size_t j = i;
      while (j < b.x.size() && ax.valid(b.lo[j]) && ax.valid(b.hi[j])) ++j;
      if (j > i) {
        o << "<polygon fill=\"" << b.color << "\" fill-opacity=\"" << b.opacity
          << "\" stroke=\"none\" points=\"";
        for (size_t k = i; k < j; ++k) o << num(ax.px(b.x[k])) << "," << num(ax.py(b.hi[k])) << " ";
        for (size_t k = j; k-- > i;) o << num(ax.px(b.x[k])) << "," << num(ax.py(b.lo[k])) << " ";
        o << "\"/>\n";
      }
      i = j + 1;
    }
  }
  for (const auto& r : spec.references) {
    if (!ax.valid(r.y)) continue;
    o << "<line x1=\"" << kLeft << "\" y1=\"" << num(ax.py(r.y)) << "\" x2=\"" << num(kLeft + w)
      << "\" y2=\"" << num(ax.py(r.y)) << "\" stroke=\"" << r.color
      << "\" stroke-width=\"1.5\" stroke-dasharray=\"" << r.dash << "\"/>\n";
  }
  for (const auto& s : spec.series) {
    o << "<polyline fill=\"none\" stroke=\"" << s.color << "\" stroke-width=\"" << s.width_px
      << "\" stroke-opacity=\"" << s.opacity << "\" stroke-linejoin=\"round\"";
    if (!s.dash.empty()) o << " stroke-dasharray=\"" << s.dash << "\"";
    o << " points=\"";
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (ax.valid(s.y[i])) o << num(ax.px(s.x[i])) << "," << num(ax.py(s.y[i])) << " ";
    }
    o << "\"/>\n";
  }
}

// The legend, to the right of the plot area.
void draw_legend(std::ostringstream& o, const PlotSpec& spec, const Axes& ax) {
  const double w = ax.w;
  double ly = kTop + 8;
  const double lx = kLeft + w + 16;
  auto legend_line = [&](const std::string& label, const std::string& color,
                         const std::string& dash, double width, double opacity) {
    o << "<line x1=\"" << num(lx) << "\" y1=\"" << num(ly) << "\" x2=\"" << num(lx + 26)
      << "\" y2=\"" << num(ly) << "\" stroke=\"" << color << "\" stroke-width=\"" << width
      << "\" stroke-opacity=\"" << opacity << "\"";
    if (!dash.empty()) o << " stroke-dasharray=\"" << dash << "\"";
    o << "/>\n<text x=\"" << num(lx + 32) << "\" y=\"" << num(ly + 4) << "\" font-size=\"11\">"
      << escape_xml(label) << "</text>\n";
    ly += 18;
  };
  for (const auto& s : spec.series) {
    if (!s.label.empty()) legend_line(s.label, s.color, s.dash, s.width_px, s.opacity);
  }
  for (const auto& b : spec.bands) {
    if (b.label.empty()) continue;
    o << "<rect x=\"" << num(lx) << "\" y=\"" << num(ly - 6)
      << "\" width=\"26\" height=\"12\" fill=\"" << b.color << "\" fill-opacity=\"" << b.opacity
      << "\"/>\n<text x=\"" << num(lx + 32) << "\" y=\"" << num(ly + 4) << "\">"
      << escape_xml(b.label) << "</text>\n";
    ly += 18;
  }
  for (const auto& r : spec.references) legend_line(r.label, r.color, r.dash, 1.5, 1.0);
}

}  // namespace

std::string render_svg(const PlotSpec& spec) {
  const PlotFrame f = frame_of(spec);
  std::ostringstream o;
  draw_frame(o, spec, f);
  draw_data(o, spec, f.ax);
  draw_legend(o, spec, f.ax);
  o << "</svg>\n";
  return o.str();
}

}  // namespace qavatar_bringup::report
