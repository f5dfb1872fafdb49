#include "process_group.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <iomanip>
#include <sstream>

#include "launch_file.hpp"

extern char** environ;

namespace qavatar_bringup {

namespace {

using Clock = std::chrono::steady_clock;

// One write(2) per line: our output is never interleaved mid-line.
void write_line(int fd, const std::string& text) {
  const std::string line = text + "\n";
  size_t done = 0;
  while (done < line.size()) {
    const ssize_t n = ::write(fd, line.data() + done, line.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;  // our stdout is gone; keep supervising
    done += static_cast<size_t>(n);
  }
}

void report(const std::string& text) { write_line(STDOUT_FILENO, "[launch] " + text); }

std::string signal_name(int sig) {
  switch (sig) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    case SIGKILL:
      return "SIGKILL";
    case SIGHUP:
      return "SIGHUP";
    case SIGSEGV:
      return "SIGSEGV";
    case SIGABRT:
      return "SIGABRT";
    default:
      return "signal " + std::to_string(sig);
  }
}

std::string describe_status(int status) {
  if (WIFEXITED(status)) return "exited with code " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    return "killed by signal " + std::to_string(sig) + " (" + signal_name(sig) + ")";
  }
  return "ended (status " + std::to_string(status) + ")";
}

Clock::duration after(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

std::string seconds(double s) {
  std::ostringstream out;
  out << std::setprecision(3) << s << " s";
  return out.str();
}

}  // namespace

std::vector<std::string> LineSplitter::push(const char* data, size_t size) {
  std::vector<std::string> lines;
  pending_.append(data, size);
  size_t start = 0;
  for (;;) {
    const size_t nl = pending_.find('\n', start);
    if (nl == std::string::npos) break;
    lines.push_back(pending_.substr(start, nl - start));
    start = nl + 1;
  }
  pending_.erase(0, start);
  while (pending_.size() >= kMaxLine) {
    lines.push_back(pending_.substr(0, kMaxLine));
    pending_.erase(0, kMaxLine);
  }
  return lines;
}

std::vector<std::string> LineSplitter::finish() {
  std::vector<std::string> lines;
  if (!pending_.empty()) lines.push_back(pending_);
  pending_.clear();
  return lines;
}

struct ProcessGroup::Child {
  ProcessSpec spec;
  pid_t pid = -1;         // > 0 while running (it is also its process group id)
  int fds[2] = {-1, -1};  // read ends of its stdout and stderr pipes
  LineSplitter lines[2];
  bool waiting_respawn = false;
  Clock::time_point respawn_at;
  bool ok = true;  // its last end was a success
  int sent = 0;    // the last signal we sent it
};

ProcessGroup::ProcessGroup(std::vector<ProcessSpec> specs, double grace_s) : grace_s_(grace_s) {
  for (auto& s : specs) {
    children_.emplace_back();
    children_.back().spec = std::move(s);
  }
}

ProcessGroup::~ProcessGroup() { kill_all_now(); }

void ProcessGroup::start(Child& c) {
  int out[2], err[2];
  if (::pipe2(out, O_CLOEXEC) != 0) throw std::runtime_error("pipe failed");
  if (::pipe2(err, O_CLOEXEC) != 0) {
    ::close(out[0]);
    ::close(out[1]);
    throw std::runtime_error("pipe failed");
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  // stdin from /dev/null: in its own process group a terminal read would stop it (SIGTTIN).
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, out[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, err[1], STDERR_FILENO);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none, all;
  sigemptyset(&none);
  sigfillset(&all);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setsigdefault(&attr, &all);  // we ignore SIGPIPE; the node must not inherit it
  posix_spawnattr_setpgroup(&attr, 0);
  posix_spawnattr_setflags(&attr,
                           POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  std::vector<char*> argv;
  for (auto& a : c.spec.argv) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  std::vector<std::string> env_s;  // the launcher's environment, then the entry's set_env
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string kv = *e;
    if (c.spec.env.count(kv.substr(0, kv.find('='))) == 0) env_s.push_back(kv);
  }
  for (const auto& [k, v] : c.spec.env) env_s.push_back(k + "=" + v);
  std::vector<char*> envp;
  for (auto& e : env_s) envp.push_back(e.data());
  envp.push_back(nullptr);
  const int rc = posix_spawn(&pid, argv[0], &actions, &attr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  ::close(out[1]);
  ::close(err[1]);
  if (rc != 0) {
    ::close(out[0]);
    ::close(err[0]);
    c.pid = -1;
    c.ok = false;
    ended(c, "could not be started: " + c.spec.argv[0] + ": " + std::strerror(rc));
    return;
  }
  c.pid = pid;
  c.fds[0] = out[0];
  c.fds[1] = err[0];
  for (int fd : c.fds) ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK);
  c.sent = 0;
  report("started " + c.spec.name + " (pid " + std::to_string(pid) +
         "): " + shell_join(c.spec.argv));
}

// Forwards what is readable now; `drain`: until the pipe is empty, then closes it (the process
// is gone; a grandchild still holding the pipe is not waited for).
void ProcessGroup::read_output(Child& c, bool drain) {
  for (int k = 0; k < 2; ++k) {
    if (c.fds[k] < 0) continue;
    const int target = k == 0 ? STDOUT_FILENO : STDERR_FILENO;
    const std::string prefix = "[" + c.spec.name + "] ";
    bool eof = false;
    char buf[16384];
    for (;;) {
      const ssize_t n = ::read(c.fds[k], buf, sizeof buf);
      if (n > 0) {
        for (const auto& line : c.lines[k].push(buf, static_cast<size_t>(n))) {
          write_line(target, prefix + line);
        }
        if (!drain) break;
        continue;
      }
      if (n < 0 && errno == EINTR) continue;
      eof = (n == 0);
      break;  // EAGAIN: nothing more now
    }
    if (eof || drain) {
      for (const auto& line : c.lines[k].finish()) write_line(target, prefix + line);
      ::close(c.fds[k]);
      c.fds[k] = -1;
    }
  }
}

void ProcessGroup::reap() {
  for (auto& c : children_) {
    if (c.pid <= 0) continue;
    int status = 0;
    const pid_t r = ::waitpid(c.pid, &status, WNOHANG);
    if (r != c.pid) continue;
    c.pid = -1;
    read_output(c, /*drain=*/true);
    // Dying of the SIGINT we sent is the polite way to stop (default handler).
    c.ok = (WIFEXITED(status) && WEXITSTATUS(status) == 0) ||
           (WIFSIGNALED(status) && WTERMSIG(status) == SIGINT && c.sent == SIGINT);
    ended(c, describe_status(status));
  }
}

void ProcessGroup::ended(Child& c, const std::string& how) {
  std::string text = c.spec.name + " " + how;
  // Respawning and required: restarted after a failure, and a clean end ends the launch.
  const bool respawn = c.spec.respawn && !(c.spec.required && c.ok);
  if (stop_stage_ == 0 && respawn) {
    c.waiting_respawn = true;
    c.respawn_at = Clock::now() + after(c.spec.respawn_delay_s);
    text += "; respawning in " + seconds(c.spec.respawn_delay_s);
  } else if (stop_stage_ == 0 && c.spec.required) {
    text += "; it is required: shutting down";
  }
  report(text);
  if (stop_stage_ == 0 && c.spec.required && !respawn) stop_all(SIGINT);
}

void ProcessGroup::stop_all(int sig) {
  std::string names;
  for (auto& c : children_) {
    c.waiting_respawn = false;  // a stop cancels pending restarts
    if (c.pid <= 0) continue;
    ::kill(-c.pid, sig);  // the whole process group: helpers the node started too
    c.sent = sig;
    names += (names.empty() ? "" : ", ") + c.spec.name;
  }
  stop_stage_ = sig == SIGINT ? 1 : sig == SIGTERM ? 2 : 3;
  if (!names.empty()) report("sending " + signal_name(sig) + " to " + names);
}

void ProcessGroup::kill_all_now() {
  for (auto& c : children_) {
    if (c.pid > 0) {
      ::kill(-c.pid, SIGKILL);
      ::waitpid(c.pid, nullptr, 0);
      c.pid = -1;
    }
    for (int& fd : c.fds) {
      if (fd >= 0) ::close(fd);
      fd = -1;
    }
  }
}

int ProcessGroup::run(const qavatar_msgs::ShutdownSignal& shutdown) {
  ::signal(SIGPIPE, SIG_IGN);  // a closed stdout must not kill us and orphan the nodes
  for (auto& c : children_) {
    if (stop_stage_ == 0) start(c);  // a required node that could not start stops the rest
  }
  auto deadline = Clock::time_point::max();
  for (;;) {
    if (stop_stage_ == 0 && shutdown.requested()) {
      const int sig = shutdown.signal_number();
      report((sig != 0 ? signal_name(sig) + " received" : std::string("stop requested")) +
             ": shutting down");
      stop_all(SIGINT);
    }
    const bool any_running =
        std::any_of(children_.begin(), children_.end(), [](const Child& c) { return c.pid > 0; });
    const bool any_pending = std::any_of(children_.begin(), children_.end(),
                                         [](const Child& c) { return c.waiting_respawn; });
    if (!any_running && !any_pending) break;
    const auto now = Clock::now();
    if (stop_stage_ > 0 && deadline == Clock::time_point::max()) {
      deadline = now + after(grace_s_);
    }
    if (stop_stage_ > 0 && stop_stage_ < 3 && now >= deadline) {
      report("still running after " + seconds(grace_s_) + " (grace)");
      stop_all(stop_stage_ == 1 ? SIGTERM : SIGKILL);
      deadline = stop_stage_ < 3 ? now + after(grace_s_) : Clock::time_point::max();
    }
    for (auto& c : children_) {
      if (c.waiting_respawn && now >= c.respawn_at) {
        c.waiting_respawn = false;
        start(c);  // when it cannot start, ended() schedules the next try
      }
    }
    std::vector<pollfd> fds;
    std::vector<Child*> owners;
    for (auto& c : children_) {
      for (int fd : c.fds) {
        if (fd < 0) continue;
        fds.push_back({fd, POLLIN, 0});
        owners.push_back(&c);
      }
    }
    // 20 ms: the latency of noticing exits, signals and deadlines (waitpid is polled).
    if (::poll(fds.data(), fds.size(), 20) > 0) {
      for (size_t i = 0; i < fds.size(); ++i) {
        if (fds[i].revents != 0) read_output(*owners[i], false);
      }
    }
    reap();
  }
  // Pipes still open belong to processes that exited (held by a grandchild): close them.
  for (auto& c : children_) read_output(c, /*drain=*/true);
  std::string failed;
  for (const auto& c : children_) {
    if (!c.ok) failed += (failed.empty() ? "" : ", ") + c.spec.name;
  }
  const bool all_ok = failed.empty();
  report(all_ok ? "all nodes exited cleanly" : "done; did not end cleanly: " + failed);
  return all_ok ? 0 : 1;
}

}  // namespace qavatar_bringup
