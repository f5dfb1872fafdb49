#pragma once

// A group of child processes supervised like `ros2 launch` does: each in its own process group
// (so a terminal's Ctrl-C reaches only us, and we decide the order), its stdout and stderr lines
// prefixed "[name] " and written whole, exits reported, respawn and required honoured, and an
// escalating stop (SIGINT, then SIGTERM, then SIGKILL, `grace_s` apart) that leaves nothing
// running.
#include <map>
#include <string>
#include <vector>

#include "qavatar_msgs/shutdown.hpp"

namespace qavatar_bringup {

struct ProcessSpec {
  std::string name;               // the "[name] " prefix of its lines
  std::vector<std::string> argv;  // argv[0]: the executable's path
  bool respawn = false;           // restart it whenever it exits, after respawn_delay_s
  double respawn_delay_s = 1.0;
  bool required = false;                   // when it exits, stop every process
  std::map<std::string, std::string> env;  // set in its environment (over the launcher's)
};

// Splits a byte stream into lines; a line longer than kMaxLine is cut (memory stays bounded).
class LineSplitter {
 public:
  static constexpr size_t kMaxLine = 64 * 1024;
  // Appends bytes; returns the complete lines (without '\n').
  std::vector<std::string> push(const char* data, size_t size);
  // The unterminated rest, if any (at end of stream).
  std::vector<std::string> finish();

 private:
  std::string pending_;
};

class ProcessGroup {
 public:
  ProcessGroup(std::vector<ProcessSpec> specs, double grace_s);
  ~ProcessGroup();  // kills and reaps whatever still runs (e.g. after an exception)
  ProcessGroup(const ProcessGroup&) = delete;
  ProcessGroup& operator=(const ProcessGroup&) = delete;

  // Starts every process and supervises until all have exited (none waiting to respawn).
  // A shutdown request (signal) or the exit of a required process stops the rest.
  // Returns 0 when every process last ended with code 0 (or by the SIGINT we sent it), else 1.
  int run(const qavatar_msgs::ShutdownSignal& shutdown);

 private:
  struct Child;
  void start(Child& c);
  void read_output(Child& c, bool drain);
  void reap();
  // Reports how `c` ended and applies respawn / required.
  void ended(Child& c, const std::string& how);
  void stop_all(int sig);
  void kill_all_now();

  std::vector<Child> children_;
  double grace_s_;
  int stop_stage_ = 0;  // 0 running, 1 SIGINT sent, 2 SIGTERM sent, 3 SIGKILL sent
};

}  // namespace qavatar_bringup
