// A child process for tests (hexapod::proc::ChildProcess): stderr, and optionally stdout, to files
// that are removed with it; domain-id leases and temp paths of the test process.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <string>
#include <vector>

#include "hexapod/proc/child_process.hpp"
#include "hexapod/proc/domain_lease.hpp"

namespace hexapod::dds::test {

using hexapod::proc::DomainLease;

class Child : public hexapod::proc::ChildProcess {
 public:
  // Starts argv[0] with argv; its stderr goes to stderr_path (appended to by nobody else).
  Child(const std::vector<std::string>& argv, std::string stderr_path, std::string stdout_path = "")
      : ChildProcess(argv, hexapod::proc::SpawnOptions{{}, stdout_path, stderr_path}),
        stderr_path_(std::move(stderr_path)), stdout_path_(std::move(stdout_path)) {}
  ~Child() override {
    kill_now();
    ::unlink(stderr_path_.c_str());
    if (!stdout_path_.empty()) ::unlink(stdout_path_.c_str());
  }

  std::string stdout_text() const { return hexapod::proc::read_file(stdout_path_); }
  std::string stderr_text() const { return hexapod::proc::read_file(stderr_path_); }

 private:
  std::string stderr_path_;
  std::string stdout_path_;
};

// A domain id of its own for each test, leased for the life of the test process, so tests that
// ctest runs in parallel (and experiment runs) never share one. 1..100: their ports lie below
// Linux's ephemeral range (hexapod::dds::ephemeral_overlap); with 100..229 two tests' robots once
// met (Fast DDS 2.9 takes an announcement from any domain whose datagram reaches its port).
inline std::uint32_t random_domain() {
  static std::vector<DomainLease> leases;
  leases.emplace_back(1, 100);
  return leases.back().id();
}

inline std::string temp_path(const std::string& stem) {
  return "/tmp/hexapod_dds_test_" + std::to_string(::getpid()) + "_" + stem;
}

}  // namespace hexapod::dds::test

namespace hexapod::test {

// A child whose stdout is read line by line (the emulators print their pty path first).
class PipedChild : public hexapod::proc::ChildProcess {
 public:
  explicit PipedChild(const std::vector<std::string>& argv)
      : ChildProcess(argv, hexapod::proc::SpawnOptions{{}, "", "", true}) {}
};

}  // namespace hexapod::test
