#include "pty.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sched.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>

namespace hexapod::emulator {

volatile std::sig_atomic_t g_stop = 0;

namespace {
void on_signal(int) { g_stop = 1; }
}  // namespace

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  std::signal(SIGPIPE, SIG_IGN);
}

bool try_realtime(int priority) {
  if (priority <= 0) return false;
  sched_param p{};
  p.sched_priority = priority;
  return sched_setscheduler(0, SCHED_FIFO, &p) == 0;
}

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

Pty::~Pty() {
  if (!link.empty()) ::unlink(link.c_str());
  if (slave >= 0) ::close(slave);
  if (master >= 0) ::close(master);
}

bool open_pty(Pty& pty, const std::string& link, std::string& error) {
  pty.master = posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (pty.master < 0) {
    error = std::string("posix_openpt: ") + std::strerror(errno);
    return false;
  }
  if (grantpt(pty.master) != 0 || unlockpt(pty.master) != 0) {
    error = std::string("grantpt/unlockpt: ") + std::strerror(errno);
    return false;
  }
  const char* name = ptsname(pty.master);
  if (name == nullptr) {
    error = std::string("ptsname: ") + std::strerror(errno);
    return false;
  }
  pty.path = name;
  pty.slave = ::open(name, O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (pty.slave < 0) {
    error = "open " + pty.path + ": " + std::strerror(errno);
    return false;
  }
  termios tio{};
  tcgetattr(pty.slave, &tio);
  cfmakeraw(&tio);
  tcsetattr(pty.slave, TCSANOW, &tio);
  const int flags = fcntl(pty.master, F_GETFL);
  fcntl(pty.master, F_SETFL, flags | O_NONBLOCK);
  if (!link.empty()) {
    ::unlink(link.c_str());
    if (::symlink(pty.path.c_str(), link.c_str()) != 0) {
      error = "symlink " + link + ": " + std::strerror(errno);
      return false;
    }
    pty.link = link;
  }
  return true;
}

bool write_master(int fd, const unsigned char* data, std::size_t n, int timeout_ms) {
  std::size_t done = 0;
  const double deadline = now_s() + timeout_ms / 1000.0;
  while (done < n) {
    const ssize_t w = ::write(fd, data + done, n - done);
    if (w > 0) {
      done += static_cast<std::size_t>(w);
      continue;
    }
    if (w < 0 && errno != EAGAIN && errno != EINTR) return false;
    const double left = deadline - now_s();
    if (left <= 0) return false;
    pollfd p{fd, POLLOUT, 0};
    ::poll(&p, 1, static_cast<int>(left * 1000) + 1);
  }
  return true;
}

int start_device(const char* program, const std::string& log_path, const std::string& link, std::FILE*& log, Pty& pty) {
  log = nullptr;
  if (!log_path.empty()) {
    log = std::fopen(log_path.c_str(), "a");
    if (log == nullptr) {
      std::fprintf(stderr, "%s: --log %s: %s\n", program, log_path.c_str(), std::strerror(errno));
      return 2;
    }
  }
  install_stop_handlers();
  std::string error;
  if (!open_pty(pty, link, error)) {
    std::fprintf(stderr, "%s: %s\n", program, error.c_str());
    return 1;
  }
  return 0;
}

}  // namespace hexapod::emulator
