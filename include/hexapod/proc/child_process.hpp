// A service started as a child process of the experiment runner: posix_spawn with extra
// environment variables, stdout and stderr to one log file, wait with a timeout, signals, and a
// SIGKILL on destruction so no run leaves a process behind.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace hexapod::proc {

class ChildProcess {
 public:
  // Starts argv[0] (a path) with argv and the runner's environment plus `env` ("NAME=value").
  // Throws std::runtime_error naming the program when it cannot be started.
  ChildProcess(const std::vector<std::string>& argv, const std::vector<std::string>& env, const std::string& log_path);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  // Exit status once the child has exited (128 + signal when killed by one), nullopt while it runs.
  std::optional<int> poll();
  // Waits up to `timeout` for the exit; nullopt when the child is still running.
  std::optional<int> wait(std::chrono::milliseconds timeout);
  // SIGTERM, then SIGKILL if it has not exited within `grace`. Returns the exit status.
  int terminate(std::chrono::milliseconds grace);

  const std::string& name() const { return name_; }
  const std::string& log_path() const { return log_path_; }
  // The last lines of the log, for error messages.
  std::string log_tail(std::size_t max_lines = 8) const;

 private:
  std::string name_;
  std::string log_path_;
  pid_t pid_ = -1;
  std::optional<int> status_;
};

}  // namespace hexapod::proc
