#include "qavatar_core/io/run_directory.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "qavatar_core/io/atomic_file.hpp"

namespace qavatar_core {

void record_run(const std::string& out, const std::string& resolved_yaml, int argc,
                const char* const* argv) {
  write_file_atomically(out + "/config.yaml",
                        "# resolved parameters of this run (source after '#')\n" + resolved_yaml);
  std::string command;
  for (int i = 0; i < argc; ++i) command += (i ? " " : "") + std::string(argv[i]);
  AppendFile(out + "/command.txt").append(command + "\n");
}

std::string format_duration(double s) {
  if (!std::isfinite(s) || s <= 0) return "-";
  const long total = static_cast<long>(s);
  char buf[32];
  if (total >= 3600) {
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", total / 3600, (total % 3600) / 60);
  } else {
    std::snprintf(buf, sizeof buf, "%ldm%02lds", total / 60, total % 60);
  }
  return buf;
}

}  // namespace qavatar_core
