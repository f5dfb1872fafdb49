// A tiny test-only node for the launcher's tests: prints, sleeps, ignores signals or ends in a
// chosen way. Plain C++ (no qavatar libraries), so it says only what the test asks.
//   --lines N        print "line 0" .. "line N-1" at once
//   --partial        print "hello world" in three writes 30 ms apart (one line, half lines)
//   --stderr TEXT    print TEXT on stderr
//   --ignore int|term  ignore SIGINT or SIGTERM (repeatable)
//   --exit-after S   end after S seconds: exit with --code C (default 0), or --raise SIG
// Prints "ready pid=N" once set up; on SIGINT/SIGTERM (not ignored) prints "stopping" and exits 0.
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

}  // namespace

int main(int argc, char** argv) {
  double exit_after_s = -1;
  int code = 0, raise_sig = 0, lines = 0;
  bool partial = false;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const char* v = i + 1 < argc ? argv[i + 1] : "";
    if (a == "--lines") {
      lines = std::atoi(v), ++i;
    } else if (a == "--partial") {
      partial = true;
    } else if (a == "--stderr") {
      std::fprintf(stderr, "%s\n", v), ++i;
    } else if (a == "--ignore") {
      std::signal(std::string(v) == "int" ? SIGINT : SIGTERM, SIG_IGN), ++i;
    } else if (a == "--exit-after") {
      exit_after_s = std::atof(v), ++i;
    } else if (a == "--code") {
      code = std::atoi(v), ++i;
    } else if (a == "--raise") {
      raise_sig = std::atoi(v), ++i;
    } else {
      std::fprintf(stderr, "launch_test_node: unknown argument '%s'\n", a.c_str());
      return 2;
    }
  }
  std::printf("ready pid=%d\n", static_cast<int>(getpid()));
  std::fflush(stdout);
  for (int k = 0; k < lines; ++k) std::printf("line %d\n", k);
  std::fflush(stdout);
  if (partial) {
    for (const char* piece : {"hel", "lo wor", "ld\n"}) {
      std::fputs(piece, stdout);
      std::fflush(stdout);
      std::this_thread::sleep_for(std::chrono::milliseconds(30));
    }
  }
  const auto start = std::chrono::steady_clock::now();
  while (!g_stop) {
    if (exit_after_s >= 0 &&
        std::chrono::steady_clock::now() - start > std::chrono::duration<double>(exit_after_s)) {
      if (raise_sig != 0) ::raise(raise_sig);
      return code;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::printf("stopping\n");
  return 0;
}
