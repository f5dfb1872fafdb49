#include "report/scaling.hpp"

#include <nlohmann/json.hpp>

#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "qavatar_msgs/errors.hpp"
#include "report/svg_plot.hpp"
#include "report/writers.hpp"

namespace qavatar_bringup::report {

namespace {

ScalingRow parse_row(const nlohmann::json& j) {
  ScalingRow r;
  r.method = j.at("method").get<std::string>();
  r.mode = j.at("mode").get<std::string>();
  const double sims = j.at("sims").get<double>();  // range-checked before it becomes an int
  if (!(sims >= 1 && sims <= 1e6) || sims != static_cast<double>(static_cast<int>(sims))) {
    throw std::runtime_error("sims " + std::to_string(sims) + ", expected a whole 1..1e6");
  }
  r.sims = static_cast<int>(sims);
  r.collected_per_s = j.at("collected_per_s").get<double>();
  r.inserted_per_s = j.at("inserted_per_s").get<double>();
  r.updates_per_s = j.at("updates_per_s").get<double>();
  r.utd = j.at("utd").get<double>();
  r.cpu_learner = j.at("cpu_learner").get<double>();
  r.cpu_sims = j.at("cpu_sims").get<double>();
  r.cpu_policies = j.at("cpu_policies").get<double>();
  r.cpu_server = j.at("cpu_server").get<double>();
  r.blas = j.value("blas", "");
  r.openblas_coretype = j.value("openblas_coretype", "");
  if (r.mode != "lockstep" && r.mode != "realtime") throw std::runtime_error("mode " + r.mode);
  return r;
}

// The methods in first-seen order, each with its colour.
std::vector<std::pair<std::string, std::string>> method_colors(
    const std::vector<ScalingRow>& rows) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& r : rows) {
    bool known = false;
    for (const auto& m : out) known = known || m.first == r.method;
    if (!known) {
      out.emplace_back(r.method, palette_color(out.size()));
    }
  }
  return out;
}

PlotSeries series_of(const std::vector<ScalingRow>& rows, const std::string& method,
                     const std::string& mode, double ScalingRow::*value, const std::string& label,
                     const std::string& color, const std::string& dash) {
  std::map<int, double> by_sims;  // sorted by the number of sims; a later row wins
  for (const auto& r : rows) {
    if (r.method == method && r.mode == mode) by_sims[r.sims] = r.*value;
  }
  PlotSeries s;
  s.label = label;
  s.color = color;
  s.dash = dash;
  for (const auto& [n, v] : by_sims) {
    s.x.push_back(n);
    s.y.push_back(v);
  }
  return s;
}

}  // namespace

std::vector<ScalingRow> load_scaling(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw qavatar_msgs::ConfigError("cannot read '" + path + "'");
  std::vector<ScalingRow> rows;
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    try {
      rows.push_back(parse_row(nlohmann::json::parse(line)));
    } catch (const std::exception& e) {
      throw qavatar_msgs::ConfigError(path + ":" + std::to_string(number) +
                                      ": not a `qavatar bench scaling` line (" + e.what() + ")");
    }
  }
  if (rows.empty()) throw qavatar_msgs::ConfigError(path + ": no measurement in it");
  return rows;
}

std::vector<ArmsServed> arms_served(const std::vector<ScalingRow>& rows, double min_utd) {
  std::vector<ArmsServed> out;
  for (const auto& [method, color] : method_colors(rows)) {
    ArmsServed a{method, 0};
    for (const auto& r : rows) {
      if (r.method == method && r.mode == "realtime" && r.utd >= min_utd && r.sims > a.sims) {
        a.sims = r.sims;
      }
    }
    out.push_back(a);
  }
  return out;
}

namespace {

// The two charts: lockstep rates, realtime update-to-data ratio.
std::pair<PlotSpec, PlotSpec> scaling_plots(const std::vector<ScalingRow>& rows) {
  PlotSpec rate, ratio;
  rate.title = "Lockstep sims: transitions collected (solid) and updates (dashed) per second";
  rate.x_label = ratio.x_label = "sims feeding the learner";
  rate.y_label = "per second";
  ratio.title = "Realtime sims at 20 Hz: update-to-data ratio held";
  ratio.y_label = "updates / transitions collected";
  rate.height_px = ratio.height_px = 320;
  for (const auto& [method, color] : method_colors(rows)) {
    rate.series.push_back(series_of(rows, method, "lockstep", &ScalingRow::collected_per_s,
                                    method + " collected", color, ""));
    rate.series.push_back(series_of(rows, method, "lockstep", &ScalingRow::updates_per_s,
                                    method + " updates", color, "6,3"));
    ratio.series.push_back(
        series_of(rows, method, "realtime", &ScalingRow::utd, method, color, ""));
  }
  ratio.references.push_back({"UTD 0.95", "#888", 0.95, "6,4"});
  return {rate, ratio};
}

}  // namespace

std::string scaling_svg(const std::vector<ScalingRow>& rows) {
  const auto [rate, ratio] = scaling_plots(rows);
  return "<figure>" + render_svg(rate) + "</figure>\n<figure>" + render_svg(ratio) + "</figure>\n";
}

std::string scaling_svg_file(const std::vector<ScalingRow>& rows) {
  const auto [rate, ratio] = scaling_plots(rows);
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << rate.width_px << "\" height=\""
    << rate.height_px + ratio.height_px << "\">\n<rect width=\"100%\" height=\"100%\" "
    << "fill=\"white\"/>\n<g>" << render_svg(rate) << "</g>\n<g transform=\"translate(0,"
    << rate.height_px << ")\">" << render_svg(ratio) << "</g>\n</svg>\n";
  return o.str();
}

std::string scaling_html(const std::vector<ScalingRow>& rows, const std::string& command) {
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
       "<title>qavatar scaling</title>\n<style>"
    << kPageStyle
    << "</style></head><body>\n"
       "<h1>One learner, several sims</h1>\n<p>From <code>"
    << escape_xml(command) << "</code>; BLAS " << escape_xml(rows.front().blas)
    << ", OPENBLAS_CORETYPE " << escape_xml(rows.front().openblas_coretype)
    << ". CPU shares: 1.0 is one core; sims and policy nodes summed over all of them.</p>\n"
    << scaling_svg(rows) << "<p>Arms one learner serves in realtime with UTD ≥ 0.95: ";
  bool first = true;
  for (const auto& a : arms_served(rows, 0.95)) {
    o << (first ? "" : "; ") << escape_xml(a.method) << " " << a.sims;
    first = false;
  }
  o << ".</p>\n<table><tr><th class=\"l\">method</th><th class=\"l\">mode</th><th>sims</th>"
       "<th>collected/s</th><th>inserted/s</th><th>updates/s</th><th>UTD</th>"
       "<th>CPU learner</th><th>CPU sims</th><th>CPU policies</th><th>CPU server</th></tr>\n";
  for (const auto& r : rows) {
    o << "<tr><td class=\"l\">" << escape_xml(r.method) << "</td><td class=\"l\">"
      << escape_xml(r.mode) << "</td><td>" << r.sims << "</td><td>"
      << format_number(r.collected_per_s) << "</td><td>" << format_number(r.inserted_per_s)
      << "</td><td>" << format_number(r.updates_per_s) << "</td><td>" << format_number(r.utd, 3)
      << "</td><td>" << format_number(r.cpu_learner, 2) << "</td><td>"
      << format_number(r.cpu_sims, 2) << "</td><td>" << format_number(r.cpu_policies, 2)
      << "</td><td>" << format_number(r.cpu_server, 2) << "</td></tr>\n";
  }
  o << "</table>\n</body></html>\n";
  return o.str();
}

}  // namespace qavatar_bringup::report
