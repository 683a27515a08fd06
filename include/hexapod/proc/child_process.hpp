// A program started as a child process, for the experiment runner and the tests: posix_spawn
// with extra environment variables, stdout and stderr to files (or stdout on a pipe, read line by
// line), wait with a timeout, signals, and a SIGKILL on destruction so no child is left behind.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace hexapod::proc {

struct SpawnOptions {
  std::vector<std::string> env;    // "NAME=value", over the parent's environment
  std::string stdout_path;         // "": inherited
  std::string stderr_path;         // "": inherited; the same path as stdout_path: one file for both
  bool stdout_pipe = false;        // stdout on a pipe for read_line(); stdout_path is then unused
  bool own_process_group = false;  // a Ctrl-C on the terminal reaches the parent only
};

class ChildProcess {
 public:
  // Starts argv[0] (a path) with argv. Throws std::runtime_error naming the program when it
  // cannot be started. stdin is /dev/null; the signal mask is cleared.
  ChildProcess(const std::vector<std::string>& argv, const SpawnOptions& options);
  // The runner's form: stdout and stderr to one log file, in a process group of its own.
  ChildProcess(const std::vector<std::string>& argv, const std::vector<std::string>& env, const std::string& log_path);
  virtual ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  // Exit status once the child has exited (128 + signal when killed by one), nullopt while it runs.
  std::optional<int> poll();
  // Waits up to `timeout` for the exit; nullopt when the child is still running.
  std::optional<int> wait(std::chrono::milliseconds timeout);
  // SIGTERM, then SIGKILL if it has not exited within `grace`. Returns the exit status.
  int terminate(std::chrono::milliseconds grace);
  // Sends `sig` while the child runs.
  void signal(int sig) const;
  // SIGKILL and reap.
  void kill_now();
  bool running() { return !poll().has_value(); }
  pid_t pid() const { return status_ ? -1 : pid_; }  // -1 once reaped

  // The next line of a piped stdout within `timeout`, or "" (the emulators print their pty first).
  std::string read_line(std::chrono::milliseconds timeout);

  const std::string& name() const { return name_; }
  const std::string& log_path() const { return options_.stdout_path; }
  // The last lines of the stdout file, for error messages.
  std::string log_tail(std::size_t max_lines = 8) const;

 private:
  SpawnOptions options_;
  std::string name_;
  pid_t pid_ = -1;
  int pipe_ = -1;
  std::optional<int> status_;
};

// The whole of a file ("" if it cannot be read).
std::string read_file(const std::string& path);

}  // namespace hexapod::proc
