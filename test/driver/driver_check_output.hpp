#pragma once

// Running `qavatar driver-check` and reading its pass/fail table in the system tests.
#include <chrono>
#include <string>
#include <vector>

#include "qavatar_msgs/testing/child_process.hpp"

namespace qavatar_system_tests {

struct CheckResult {
  int exit_code;
  std::string output;  // stdout and stderr
};

// Runs driver-check (the QAVATAR_DRIVER_CHECK executable) with `args` on `domain` to its end.
inline CheckResult driver_check(int domain, const std::vector<std::string>& args) {
  qavatar_msgs::testing::Child check(QAVATAR_DRIVER_CHECK, args, domain, /*merge_stderr=*/true);
  std::string out;
  for (std::string line = check.read_line(); !line.empty(); line = check.read_line())
    out += line + "\n";
  return {check.wait(std::chrono::seconds(30)), out};
}

// The lines of driver-check's table whose result is FAIL.
inline std::vector<std::string> failed_rows(const std::string& output) {
  std::vector<std::string> rows;
  size_t start = 0;
  while (start < output.size()) {
    size_t end = output.find('\n', start);
    if (end == std::string::npos) end = output.size();
    const std::string line = output.substr(start, end - start);
    if (line.find(" FAIL ") != std::string::npos) rows.push_back(line);
    start = end + 1;
  }
  return rows;
}

// The rows that time the arm's answer to a command change: an arm that answers over many
// control periods (robosuite's soft default controller, task version 3) fails some of them,
// and which ones depends on where the previous check left the arm.
inline bool is_response_row(const std::string& row) {
  for (const char* name :
       {"out-of-range command clamped", "velocity within the limit",
        "watchdog hold after commands stop", "NaN command rejected", "Inf command rejected"}) {
    if (row.rfind(name, 0) == 0) return true;
  }
  return false;
}

}  // namespace qavatar_system_tests
