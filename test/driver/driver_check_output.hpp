#pragma once

// Reading `qavatar driver-check`'s pass/fail table in the system tests.
#include <string>
#include <vector>

namespace qavatar_system_tests {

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

}  // namespace qavatar_system_tests
