#pragma once

// Line charts as inline SVG (no script, no external assets): what `qavatar report` draws.
#include <string>
#include <vector>

#include "qavatar_msgs/text.hpp"

namespace qavatar_bringup::report {

struct PlotSeries {
  std::string label;  // legend text; empty: not in the legend
  std::string color;  // CSS colour, e.g. "#1f77b4"
  std::vector<double> x, y;
  double width_px = 2.0;
  std::string dash;  // SVG stroke-dasharray, empty for solid
  double opacity = 1.0;
};

// A shaded band between lo and hi; drawn as one polygon per run of consecutive points.
struct PlotBand {
  std::string label;
  std::string color;
  std::vector<double> x, lo, hi;
  double opacity = 0.2;
};

// A horizontal reference line across the plot (a baseline score, a threshold).
struct PlotReference {
  std::string label;
  std::string color;
  double y = 0.0;
  std::string dash = "6,4";
};

struct PlotSpec {
  std::string title;
  std::string x_label;
  std::string y_label;
  bool log_y = false;  // non-positive values are left out on a log axis
  int width_px = 1100;
  int height_px = 380;
  std::vector<PlotBand> bands;
  std::vector<PlotSeries> series;
  std::vector<PlotReference> references;
};

std::string render_svg(const PlotSpec& spec);

// The report's series colours (matplotlib's first eight), cycled: colour i of a chart.
const char* palette_color(size_t i);

using qavatar_msgs::escape_xml;  // for text inside HTML or SVG

}  // namespace qavatar_bringup::report
