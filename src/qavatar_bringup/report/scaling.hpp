#pragma once

// The learner's scaling with the number of sims (`qavatar bench scaling` JSON lines) as a page in
// the report's style: transitions collected and updates per second, the update-to-data ratio
// held, and each process's CPU share, against the number of sims, per method and sim mode.
#include <string>
#include <vector>

namespace qavatar_bringup::report {

struct ScalingRow {
  std::string method, mode;  // "sac" | "qavatar_cpu" | ...; "lockstep" | "realtime"
  int sims = 0;
  double collected_per_s = 0, inserted_per_s = 0, updates_per_s = 0, utd = 0;
  double cpu_learner = 0, cpu_sims = 0, cpu_policies = 0, cpu_server = 0;
  std::string blas, openblas_coretype;
};

// One row per line of `qavatar bench scaling` output (blank lines skipped); throws ConfigError
// naming the file and line of one that is not such an object.
std::vector<ScalingRow> load_scaling(const std::string& path);

// For each method of `rows`: the most realtime sims measured with utd >= min_utd (0: none).
struct ArmsServed {
  std::string method;
  int sims = 0;
};
std::vector<ArmsServed> arms_served(const std::vector<ScalingRow>& rows, double min_utd);

// The two charts (lockstep collection rate; realtime update-to-data ratio), as figures of inline
// SVG for a page, and as one standalone SVG file (the charts one above the other).
std::string scaling_svg(const std::vector<ScalingRow>& rows);
std::string scaling_svg_file(const std::vector<ScalingRow>& rows);
// A self-contained page: the charts, the table of every row, what ran (`command`).
std::string scaling_html(const std::vector<ScalingRow>& rows, const std::string& command);

}  // namespace qavatar_bringup::report
