#pragma once

// Test helpers for multi-process tests of any package: a per-process DDS domain id and a child
// process with its stdout on a pipe and its own ROS_DOMAIN_ID. Header-only; tests only.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace qavatar_msgs::testing {

// A DDS domain id (10..209) private to this test process and `offset`, so that tests running
// at once (ctest -j2) never see each other: each domain is claimed with an flock on
// /tmp/qavatar_test_domain_<id>.lock, held until the process exits (the descriptor is kept
// open on purpose), and one another process holds is skipped. The same offset gives the same
// domain for the whole process.
inline int private_domain(int offset = 0) {
  static std::mutex mutex;
  static std::map<int, int> claimed;  // offset -> domain
  std::lock_guard<std::mutex> lock(mutex);
  const auto it = claimed.find(offset);
  if (it != claimed.end()) return it->second;
  const int first = static_cast<int>((getpid() + offset) % 200);
  for (int i = 0; i < 200; ++i) {
    const int domain = 10 + (first + i) % 200;
    bool ours = false;
    for (const auto& c : claimed) ours = ours || c.second == domain;
    if (ours) continue;
    const std::string path = "/tmp/qavatar_test_domain_" + std::to_string(domain) + ".lock";
    const int fd = open(path.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0666);
    if (fd < 0) continue;
    if (flock(fd, LOCK_EX | LOCK_NB) == 0) return claimed[offset] = domain;
    close(fd);
  }
  return claimed[offset] = 10 + first;  // every domain claimed: share one, as before
}

// "name stats a=1 b=2 ..." -> {a: 1, b: 2}: the one stats line a node prints at exit.
inline std::map<std::string, uint64_t> parse_stats(const std::string& line) {
  std::map<std::string, uint64_t> out;
  size_t pos = line.find("stats ");
  if (pos == std::string::npos) return out;
  const std::string rest = line.substr(pos + 6);
  size_t start = 0;
  while (start < rest.size()) {
    size_t end = rest.find(' ', start);
    if (end == std::string::npos) end = rest.size();
    const std::string kv = rest.substr(start, end - start);
    const size_t eq = kv.find('=');
    if (eq != std::string::npos) out[kv.substr(0, eq)] = std::stoull(kv.substr(eq + 1));
    start = end + 1;
  }
  return out;
}

class Child {
 public:
  // merge_stderr: the child's stderr goes to the same pipe (to assert on its log lines).
  Child(const std::string& exe, const std::vector<std::string>& args, int domain,
        bool merge_stderr = false) {
    std::vector<std::string> argv_s = {exe};
    argv_s.insert(argv_s.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    std::vector<std::string> env_s;
    for (char** e = environ; *e != nullptr; ++e) {
      if (std::string(*e).rfind("ROS_DOMAIN_ID=", 0) != 0) env_s.emplace_back(*e);
    }
    env_s.push_back("ROS_DOMAIN_ID=" + std::to_string(domain));
    std::vector<char*> envp;
    for (auto& e : env_s) envp.push_back(e.data());
    envp.push_back(nullptr);
    int fds[2];
    if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
    if (merge_stderr) posix_spawn_file_actions_adddup2(&actions, fds[1], STDERR_FILENO);
    posix_spawn_file_actions_addclose(&actions, fds[0]);
    if (posix_spawn(&pid_, exe.c_str(), &actions, nullptr, argv.data(), envp.data()) != 0) {
      throw std::runtime_error("cannot start " + exe);
    }
    posix_spawn_file_actions_destroy(&actions);
    close(fds[1]);
    out_ = fdopen(fds[0], "r");
  }
  ~Child() {
    if (pid_ > 0 && !reaped_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    if (out_ != nullptr) fclose(out_);
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  // Next line of the child's stdout ("" at end of file, and for an empty line: see at_end()).
  std::string read_line() {
    char buf[4096];
    if (fgets(buf, sizeof buf, out_) == nullptr) return "";
    std::string s(buf);
    if (!s.empty() && s.back() == '\n') s.pop_back();
    return s;
  }
  // Reads lines until one starts with `prefix` (returned; "" at the end of the output); the
  // lines before it are appended to `*seen` when given.
  std::string read_until(const std::string& prefix, std::string* seen = nullptr) {
    return read_until_match([&](const std::string& l) { return l.rfind(prefix, 0) == 0; }, seen);
  }
  // The same for a line that holds `text` anywhere (a launcher prefixes lines "[name] ").
  std::string read_until_containing(const std::string& text, std::string* seen = nullptr) {
    return read_until_match([&](const std::string& l) { return l.find(text) != std::string::npos; },
                            seen);
  }
  // Every line left until end of file, each followed by '\n'.
  std::string read_all() {
    std::string text;
    for (std::string line = read_line(); !at_end() || !line.empty(); line = read_line())
      text += line + "\n";
    return text;
  }
  // Whether the child's stdout reached end of file.
  bool at_end() const { return std::feof(out_) != 0; }
  void signal(int sig) { kill(pid_, sig); }
  pid_t pid() const { return pid_; }
  // Exit code, or -1 when it did not exit within the timeout.
  int wait(std::chrono::duration<double> timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    int status = 0;
    while (waitpid(pid_, &status, WNOHANG) == 0) {
      if (std::chrono::steady_clock::now() > deadline) return -1;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    reaped_ = true;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }

 private:
  template <typename Match>
  std::string read_until_match(const Match& match, std::string* seen) {
    for (std::string line = read_line(); !line.empty(); line = read_line()) {
      if (match(line)) return line;
      if (seen != nullptr) *seen += line + "\n";
    }
    return "";
  }
  pid_t pid_ = -1;
  bool reaped_ = false;
  FILE* out_ = nullptr;
};

}  // namespace qavatar_msgs::testing
