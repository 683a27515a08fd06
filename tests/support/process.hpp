// A child process for tests: posix_spawn, stderr (and optionally stdout) to files, wait with a
// timeout, signals, kill on scope exit.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <fstream>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "hexapod/proc/domain_lease.hpp"

extern char** environ;

namespace hexapod::dds::test {

using hexapod::proc::DomainLease;

class Child {
 public:
  // Starts argv[0] with argv; its stderr goes to stderr_path (appended to by nobody else).
  Child(const std::vector<std::string>& argv, std::string stderr_path, std::string stdout_path = "")
      : stderr_path_(std::move(stderr_path)), stdout_path_(std::move(stdout_path)) {
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, stderr_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (!stdout_path_.empty())
      posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, stdout_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int rc = posix_spawn(&pid_, args[0], &actions, nullptr, args.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) throw std::runtime_error("posix_spawn " + argv[0] + " failed: " + std::to_string(rc));
  }
  ~Child() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      int status = 0;
      ::waitpid(pid_, &status, 0);
    }
    ::unlink(stderr_path_.c_str());
    if (!stdout_path_.empty()) ::unlink(stdout_path_.c_str());
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  // Exit code once the child has exited, nullopt on timeout (the child is then still running).
  // A child killed by a signal gives 128 + signal number.
  std::optional<int> wait(std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (true) {
      int status = 0;
      const pid_t r = ::waitpid(pid_, &status, WNOHANG);
      if (r == pid_) {
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      if (std::chrono::steady_clock::now() >= end) return std::nullopt;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }

  // Sends a signal (SIGKILL for "kill -9").
  void signal(int sig) const {
    if (pid_ > 0) ::kill(pid_, sig);
  }
  pid_t pid() const { return pid_; }  // -1 once reaped
  bool running() {
    if (pid_ <= 0) return false;
    return !wait(std::chrono::milliseconds(0)).has_value();
  }

  std::string stdout_text() const { return read_file(stdout_path_); }
  std::string stderr_text() const { return read_file(stderr_path_); }

 private:
  static std::string read_file(const std::string& path) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }

  pid_t pid_ = -1;
  std::string stderr_path_;
  std::string stdout_path_;
};

// A domain id of its own for each test, leased for the life of the test process, so tests that
// ctest runs in parallel (and experiment runs) never share one.
inline std::uint32_t random_domain() {
  static std::vector<DomainLease> leases;
  leases.emplace_back(100, 229);
  return leases.back().id();
}

inline std::string temp_path(const std::string& stem) {
  return "/tmp/hexapod_dds_test_" + std::to_string(::getpid()) + "_" + stem;
}

}  // namespace hexapod::dds::test
