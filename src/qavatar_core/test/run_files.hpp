#pragma once

// Reading a run directory's files in tests.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace qavatar_core::test {

// A fresh (removed) directory path under the test temp dir, unique per process.
inline std::string temp_dir(const std::string& name) {
  const std::string dir =
      ::testing::TempDir() + "/qavatar_trainer_" + name + "_" + std::to_string(::getpid());
  std::filesystem::remove_all(dir);
  return dir;
}

inline std::vector<std::string> lines_of(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

// Drops the wall-clock columns (time_elapsed, fps), which differ between runs.
inline std::string without_time_columns(const std::string& row) {
  std::stringstream ss(row);
  std::string cell, out;
  int i = 0;
  while (std::getline(ss, cell, ',')) {
    if (i != 1 && i != 2) out += cell + ",";
    ++i;
  }
  return out;
}

}  // namespace qavatar_core::test
