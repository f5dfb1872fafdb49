#include "qavatar_msgs/shutdown.hpp"

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <stdexcept>

namespace qavatar_msgs {

namespace {

// The handler may run on any thread (libraries such as OpenBLAS start threads before main, so
// blocking the signals in main cannot route them to one thread). It only writes the signal
// number to a pipe, which is async-signal-safe; the watcher thread does the rest.
int g_pipe[2] = {-1, -1};
std::atomic<bool> g_installed{false};
struct sigaction g_previous_int, g_previous_term;

void on_signal(int sig) {
  const int saved_errno = errno;
  const char byte = static_cast<char>(sig);
  [[maybe_unused]] const ssize_t n = ::write(g_pipe[1], &byte, 1);
  errno = saved_errno;
}

}  // namespace

ShutdownSignal::ShutdownSignal() {
  if (g_installed.exchange(true)) {
    throw std::logic_error("only one ShutdownSignal may exist at a time");
  }
  if (::pipe(g_pipe) != 0) {
    g_installed = false;
    throw std::runtime_error("cannot create the shutdown pipe");
  }
  for (int fd : g_pipe) ::fcntl(fd, F_SETFD, FD_CLOEXEC);
  ::fcntl(g_pipe[1], F_SETFL, O_NONBLOCK);  // a flood of signals must never block the handler
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  ::sigaction(SIGINT, &action, &g_previous_int);
  ::sigaction(SIGTERM, &action, &g_previous_term);
  watcher_ = std::thread([this] { watch(); });
}

ShutdownSignal::~ShutdownSignal() {
  closing_ = true;
  watcher_.join();
  ::sigaction(SIGINT, &g_previous_int, nullptr);
  ::sigaction(SIGTERM, &g_previous_term, nullptr);
  ::close(g_pipe[0]);
  ::close(g_pipe[1]);
  g_pipe[0] = g_pipe[1] = -1;
  g_installed = false;
}

void ShutdownSignal::watch() {
  pollfd fd{g_pipe[0], POLLIN, 0};
  while (!closing_) {
    if (::poll(&fd, 1, 50) > 0 && (fd.revents & POLLIN)) {  // re-check closing_ every 50 ms
      char byte = 0;
      if (::read(g_pipe[0], &byte, 1) == 1) {
        signal_ = static_cast<unsigned char>(byte);
        request();
      }
    }
  }
}

void ShutdownSignal::request() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    requested_ = true;
  }
  wake_.notify_all();
}

bool ShutdownSignal::wait_for(std::chrono::duration<double> timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  return wake_.wait_for(lock, timeout, [this] { return requested_.load(); });
}

void ShutdownSignal::wait() {
  std::unique_lock<std::mutex> lock(mutex_);
  wake_.wait(lock, [this] { return requested_.load(); });
}

}  // namespace qavatar_msgs
