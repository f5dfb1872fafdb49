#include "report/run_data.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "qavatar_msgs/errors.hpp"

namespace qavatar_bringup::report {

namespace qm = qavatar_msgs;
namespace fs = std::filesystem;

namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw qm::ConfigError("cannot read '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::stringstream ss(line);
  while (std::getline(ss, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

// The largest step either file may give: a count of transitions a double holds exactly.
constexpr double kMaxStep = 9.0e15;

bool parse_double(const std::string& s, double& out) {
  if (s.empty()) return false;
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return *end == '\0' && std::isfinite(out);
}

}  // namespace

const Series& RunData::curve() const {
  static const Series kEmpty;
  const Series* s = column(curve_column);
  return s ? *s : kEmpty;
}

const Series* RunData::column(const std::string& name) const {
  const auto it = columns.find(name);
  return it == columns.end() || it->second.steps.empty() ? nullptr : &it->second;
}

std::map<std::string, Series> parse_progress_csv(const std::string& text, const std::string& source,
                                                 bool repeated_steps) {
  std::stringstream in(text);
  std::string line;
  if (!std::getline(in, line)) throw qm::ConfigError("'" + source + "' is empty");
  const auto header = split_csv_line(line);
  std::map<std::string, Series> columns;
  for (size_t c = 1; c < header.size(); ++c) columns[header[c]];
  int line_no = 1;
  int64_t last_step = -1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    const auto cells = split_csv_line(line);
    double step = 0.0;
    if (cells.size() != header.size() || !parse_double(cells[0], step)) {
      throw qm::ConfigError("'" + source + "' line " + std::to_string(line_no) + ": expected " +
                            std::to_string(header.size()) + " cells with a step first, found '" +
                            line + "'");
    }
    // A step is a count of transitions: whole, not negative, within what a double holds exactly.
    if (step < 0 || step > kMaxStep || step != std::floor(step)) {
      throw qm::ConfigError("'" + source + "' line " + std::to_string(line_no) + ": step '" +
                            cells[0] + "' is not a whole number of steps");
    }
    const auto s = static_cast<int64_t>(step);
    if (s < last_step || (s == last_step && !repeated_steps)) {
      throw qm::ConfigError("'" + source + "' line " + std::to_string(line_no) + ": step " +
                            std::to_string(s) + " does not follow step " +
                            std::to_string(last_step));
    }
    last_step = s;
    for (size_t c = 1; c < cells.size(); ++c) {
      double v = 0.0;
      if (!parse_double(cells[c], v)) continue;
      auto& series = columns[header[c]];
      series.steps.push_back(s);
      series.values.push_back(v);
    }
  }
  return columns;
}

void parse_snapshot_evals(const std::string& text, const std::string& source, RunData& run) {
  std::stringstream in(text);
  std::string line;
  int line_no = 0;
  Series out;
  int64_t episodes = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = "'" + source + "' line " + std::to_string(line_no) + ": ";
    const auto j = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
    if (!j.is_object() || !j.contains("steps") || !j["steps"].is_number_unsigned() ||
        !j.contains("episodes") || !j["episodes"].is_number_unsigned() ||
        !j.contains("mean_return") || !j["mean_return"].is_number()) {
      throw qm::ConfigError(where +
                            "expected a JSON object with integer \"steps\" and \"episodes\" "
                            "and a number \"mean_return\" (scripts/evaluate-snapshots' lines)");
    }
    // Unsigned as parsed, and range-checked before they become int64 (a step past 2^63 would
    // otherwise turn negative).
    const auto raw_step = j["steps"].get<uint64_t>();
    const auto n =
        static_cast<int64_t>(std::min<uint64_t>(j["episodes"].get<uint64_t>(), INT32_MAX));
    if (static_cast<double>(raw_step) > kMaxStep) {
      throw qm::ConfigError(where + "step " + std::to_string(raw_step) + " is out of range");
    }
    const auto step = static_cast<int64_t>(raw_step);
    if (!out.steps.empty() && step <= out.steps.back()) {
      throw qm::ConfigError(where + "step " + std::to_string(step) + " does not follow step " +
                            std::to_string(out.steps.back()));
    }
    if (episodes != 0 && n != episodes) {
      throw qm::ConfigError(where + std::to_string(n) + " episodes where the lines before have " +
                            std::to_string(episodes) +
                            ": one curve, one evaluation size (evaluate the snapshots again)");
    }
    episodes = n;
    out.steps.push_back(step);
    out.values.push_back(j["mean_return"].get<double>());
  }
  run.snapshots = std::move(out);
  run.snapshot_episodes = static_cast<int>(episodes);
}

RunData load_run(const std::string& dir, const std::string& curve_column) {
  RunData run;
  run.dir = dir;
  run.curve_column = curve_column;
  run.name = fs::path(dir).lexically_normal().filename().string();
  if (run.name.empty()) run.name = fs::path(dir).lexically_normal().parent_path().filename();
  const std::string config_path = (fs::path(dir) / "config.yaml").string();
  if (!fs::exists(config_path)) {
    throw qm::ConfigError("'" + config_path +
                          "' not found: a run directory written by qavatar train/transfer has "
                          "one (task, robot, method and seed are read from it)");
  }
  YAML::Node root;
  try {
    root = YAML::LoadFile(config_path);
  } catch (const YAML::Exception& e) {
    throw qm::ConfigError("'" + config_path + "': " + e.what());
  }
  if (!root.IsMap() || root.size() != 1) {
    throw qm::ConfigError("'" + config_path + "': expected one node name at the top, found " +
                          std::to_string(root.size()) + " keys");
  }
  const auto node = root.begin();
  run.node = node->first.as<std::string>();
  const YAML::Node params = node->second["ros__parameters"];
  if (!params || !params.IsMap()) {
    throw qm::ConfigError("'" + config_path + "': no ros__parameters under '" + run.node + "'");
  }
  for (const auto& kv : params) {
    if (kv.second.IsScalar()) run.parameters[kv.first.as<std::string>()] = kv.second.Scalar();
  }
  auto require = [&](const char* key) {
    const auto it = run.parameters.find(key);
    if (it == run.parameters.end()) {
      throw qm::ConfigError("'" + config_path + "' has no parameter '" + key + "'");
    }
    return it->second;
  };
  run.task = require("task");
  run.robot = run.parameters.count("robot") ? run.parameters["robot"] : "";
  const auto method = run.parameters.find("qavatar.method");
  run.method = method == run.parameters.end() ? "sac" : method->second;
  const std::string seed = require("seed");
  char* end = nullptr;
  run.seed = std::strtoll(seed.c_str(), &end, 10);
  if (seed.empty() || *end != '\0') {
    throw qm::ConfigError("'" + config_path + "': seed '" + seed + "' is not an integer");
  }
  const std::string progress_path = (fs::path(dir) / "progress.csv").string();
  run.columns = parse_progress_csv(read_text(progress_path), progress_path);
  if (run.curve().steps.empty()) {
    throw qm::ConfigError("'" + progress_path + "' has no " + curve_column + " values");
  }
  const std::string alpha_path = (fs::path(dir) / "alpha.csv").string();
  if (fs::exists(alpha_path)) {
    run.alpha_estimates = parse_progress_csv(read_text(alpha_path), alpha_path, true);
  }
  const std::string task_path = (fs::path(dir) / "task.yaml").string();
  if (fs::exists(task_path)) {
    try {
      run.task_version = YAML::LoadFile(task_path)["task_version"].as<int>();
    } catch (const YAML::Exception& e) {
      throw qm::ConfigError("'" + task_path + "': no task_version integer (" + e.what() + ")");
    }
  }
  const std::string snapshots_path = (fs::path(dir) / "snapshot_evals.jsonl").string();
  if (fs::exists(snapshots_path)) {
    parse_snapshot_evals(read_text(snapshots_path), snapshots_path, run);
  }
  return run;
}

std::string task_name(const RunData& run) {
  return run.task_version ? run.task + " v" + std::to_string(*run.task_version) : run.task;
}

const Baseline* find_baseline(const Baselines& baselines, const RunData& run, int* assumed) {
  for (const int version : {run.task_version.value_or(-1), -1}) {
    const auto it = baselines.find({run.task, run.robot, version});
    if (it != baselines.end()) return &it->second;
  }
  if (run.task_version) return nullptr;
  const Baseline* only = nullptr;
  for (const auto& [key, baseline] : baselines) {
    if (std::get<0>(key) != run.task || std::get<1>(key) != run.robot) continue;
    if (only != nullptr) return nullptr;  // several versions: which one is unknown
    only = &baseline;
    *assumed = std::get<2>(key);
  }
  return only;
}

Baselines load_baselines(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw qm::ConfigError("cannot read baselines '" + path + "'");
  Baselines out;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    try {
      // A JSON object is a YAML flow mapping, so yaml-cpp reads these lines.
      const YAML::Node j = YAML::Load(line);
      const std::string policy = j["policy"].as<std::string>();
      const int version = j["task_version"] ? j["task_version"].as<int>() : -1;
      Baseline& b = out[{j["task"].as<std::string>(), j["robot"].as<std::string>(), version}];
      const double score = j["mean_return"].as<double>();
      if (policy == "baseline:motionless") b.motionless = score;
      if (policy == "baseline:random") b.random = score;
    } catch (const YAML::Exception& e) {
      throw qm::ConfigError("'" + path + "' line " + std::to_string(line_no) + ": " + e.what());
    }
  }
  return out;
}

}  // namespace qavatar_bringup::report
