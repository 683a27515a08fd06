#include "hexapod/proc/child_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <deque>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace hexapod::proc {

ChildProcess::ChildProcess(const std::vector<std::string>& argv, const std::vector<std::string>& env,
                           const std::string& log_path)
    : ChildProcess(argv, SpawnOptions{env, log_path, log_path, false, true}) {}

ChildProcess::ChildProcess(const std::vector<std::string>& argv, const SpawnOptions& options) : options_(options) {
  if (argv.empty()) throw std::runtime_error("ChildProcess: empty command line");
  name_ = argv[0].substr(argv[0].find_last_of('/') + 1);
  if (::access(argv[0].c_str(), X_OK) != 0)
    throw std::runtime_error("cannot execute " + argv[0] + ": " + std::strerror(errno));
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  // Child environment: ours, minus the names `env` sets, plus `env`.
  std::vector<std::string> envs;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string entry(*e);
    bool overridden = false;
    for (const auto& mine : options_.env) {
      const auto eq = mine.find('=');
      if (entry.compare(0, eq + 1, mine, 0, eq + 1) == 0) overridden = true;
    }
    if (!overridden) envs.push_back(entry);
  }
  envs.insert(envs.end(), options_.env.begin(), options_.env.end());
  std::vector<char*> envp;
  for (auto& e : envs) envp.push_back(e.data());
  envp.push_back(nullptr);

  int out[2] = {-1, -1};
  if (options_.stdout_pipe && ::pipe2(out, O_CLOEXEC) != 0)
    throw std::runtime_error("cannot start " + argv[0] + ": pipe: " + std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  constexpr int kFlags = O_WRONLY | O_CREAT | O_TRUNC;
  if (options_.stdout_pipe) {
    posix_spawn_file_actions_adddup2(&actions, out[1], STDOUT_FILENO);
  } else if (!options_.stdout_path.empty()) {
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, options_.stdout_path.c_str(), kFlags, 0644);
  }
  if (!options_.stderr_path.empty()) {
    if (!options_.stdout_pipe && options_.stderr_path == options_.stdout_path)
      posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
    else
      posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, options_.stderr_path.c_str(), kFlags, 0644);
  }
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  // The runner blocks SIGINT/SIGTERM in its threads (SignalWatcher); children must get them back.
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none;
  sigemptyset(&none);
  posix_spawnattr_setsigmask(&attr, &none);
  short flags = POSIX_SPAWN_SETSIGMASK;
  // Own process group: a Ctrl-C on the terminal reaches the runner, which then stops its children
  // in order (gateway first, so it can render), instead of everything dying at once.
  if (options_.own_process_group) {
    posix_spawnattr_setpgroup(&attr, 0);
    flags |= POSIX_SPAWN_SETPGROUP;
  }
  posix_spawnattr_setflags(&attr, flags);
  const int rc = posix_spawn(&pid_, args[0], &actions, &attr, args.data(), envp.data());
  posix_spawnattr_destroy(&attr);
  posix_spawn_file_actions_destroy(&actions);
  if (options_.stdout_pipe) {
    ::close(out[1]);
    pipe_ = out[0];
  }
  if (rc != 0) throw std::runtime_error("cannot start " + argv[0] + ": " + std::strerror(rc));
}

ChildProcess::~ChildProcess() {
  kill_now();
  if (pipe_ >= 0) ::close(pipe_);
}

void ChildProcess::signal(int sig) const {
  if (!status_ && pid_ > 0) ::kill(pid_, sig);
}

void ChildProcess::kill_now() {
  if (status_ || pid_ <= 0) return;
  ::kill(pid_, SIGKILL);
  int status = 0;
  if (::waitpid(pid_, &status, 0) == pid_) status_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string ChildProcess::read_line(std::chrono::milliseconds timeout) {
  std::string line;
  if (pipe_ < 0) return line;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    pollfd p{pipe_, POLLIN, 0};
    if (::poll(&p, 1, 50) <= 0) continue;
    char c = 0;
    if (::read(pipe_, &c, 1) != 1) break;
    if (c == '\n') return line;
    line += c;
  }
  return "";
}

std::optional<int> ChildProcess::poll() {
  if (status_) return status_;
  int status = 0;
  if (::waitpid(pid_, &status, WNOHANG) == pid_)
    status_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return status_;
}

std::optional<int> ChildProcess::wait(std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!poll()) {
    if (std::chrono::steady_clock::now() >= end) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return status_;
}

int ChildProcess::terminate(std::chrono::milliseconds grace) {
  if (poll()) return *status_;
  ::kill(pid_, SIGTERM);
  if (wait(grace)) return *status_;
  ::kill(pid_, SIGKILL);
  return wait(std::chrono::seconds(5)).value_or(128 + SIGKILL);
}

std::string ChildProcess::log_tail(std::size_t max_lines) const {
  std::ifstream in(options_.stdout_path);
  std::deque<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    lines.push_back(line);
    if (lines.size() > max_lines) lines.pop_front();
  }
  std::string out;
  for (const auto& l : lines) out += "    " + l + "\n";
  return out;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace hexapod::proc
