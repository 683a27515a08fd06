// Two network namespaces joined by a veth pair, made for one test and removed after it (also the
// leftovers of earlier test processes that were killed before they could clean up). Addresses are
// private to the pair: 10.200.0.1 (robot side) and 10.200.0.2 (monitor side), the example network
// of the *_net profiles in qos/hexapod_qos.xml; no other interface is in either namespace except loopback.
#pragma once

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "process.hpp"

namespace hexapod::interop_test {

// Runs `ip ARGS...`, true on exit 0. stderr goes to a scratch file (quoted in the error).
inline bool ip(const std::vector<std::string>& args, std::string* err = nullptr) {
  std::vector<std::string> argv{HEXAPOD_IP};
  argv.insert(argv.end(), args.begin(), args.end());
  dds::test::Child c(argv, dds::test::temp_path("ip.err"), dds::test::temp_path("ip.out"));
  const auto rc = c.wait(std::chrono::seconds(10));
  if (err != nullptr) *err = c.stderr_text();
  return rc.value_or(-1) == 0;
}

class NetnsPair {
 public:
  static constexpr const char* kRobotAddress = "10.200.0.1";
  static constexpr const char* kMonitorAddress = "10.200.0.2";

  // multicast_route: a 224.0.0.0/4 route on both veth ends. Fast DDS still discovers across the
  // pair without it (it picks the multicast interface itself), so its absence does not prove that
  // a discovery server was needed; the discovery-server test proves only that the server works.
  explicit NetnsPair(bool multicast_route) {
    remove_stale();
    const std::string id = std::to_string(::getpid());
    robot_ = "hxr" + id;
    monitor_ = "hxm" + id;
    robot_if_ = "hxv" + id + "a";
    monitor_if_ = "hxv" + id + "b";
    const std::string& va = robot_if_;
    const std::string& vb = monitor_if_;
    const std::vector<std::vector<std::string>> steps = {
        {"netns", "add", robot_},
        {"netns", "add", monitor_},
        {"link", "add", va, "type", "veth", "peer", "name", vb},
        {"link", "set", va, "netns", robot_},
        {"link", "set", vb, "netns", monitor_},
        {"-n", robot_, "addr", "add", std::string(kRobotAddress) + "/24", "dev", va},
        {"-n", monitor_, "addr", "add", std::string(kMonitorAddress) + "/24", "dev", vb},
        {"-n", robot_, "link", "set", "lo", "up"},
        {"-n", monitor_, "link", "set", "lo", "up"},
        {"-n", robot_, "link", "set", va, "up"},
        {"-n", monitor_, "link", "set", vb, "up"},
    };
    for (const auto& s : steps) run_or_throw(s);
    if (multicast_route) {
      run_or_throw({"-n", robot_, "route", "add", "224.0.0.0/4", "dev", va});
      run_or_throw({"-n", monitor_, "route", "add", "224.0.0.0/4", "dev", vb});
    }
  }
  ~NetnsPair() { remove(); }
  NetnsPair(const NetnsPair&) = delete;
  NetnsPair& operator=(const NetnsPair&) = delete;

  const std::string& robot() const { return robot_; }
  const std::string& monitor() const { return monitor_; }
  // The veth ends: robot_if() in robot(), monitor_if() in monitor().
  const std::string& robot_if() const { return robot_if_; }
  const std::string& monitor_if() const { return monitor_if_; }

 private:
  void run_or_throw(const std::vector<std::string>& args) {
    std::string err;
    if (ip(args, &err)) return;
    std::string cmd = "ip";
    for (const auto& a : args) cmd += " " + a;
    remove();
    throw std::runtime_error("'" + cmd + "' failed: " + err);
  }
  // Deleting a namespace deletes the veth end inside it, and with it its peer.
  void remove() {
    for (const auto* ns : {&robot_, &monitor_})
      if (!ns->empty()) ip({"netns", "del", *ns});
  }
  // hxr<pid> / hxm<pid> of processes that no longer exist.
  static void remove_stale() {
    dds::test::Child c({HEXAPOD_IP, "netns", "list"}, dds::test::temp_path("netns.err"), dds::test::temp_path("netns.out"));
    c.wait(std::chrono::seconds(10));
    std::istringstream in(c.stdout_text());
    for (std::string name; in >> name;) {
      if (name.size() < 4 || (name.rfind("hxr", 0) != 0 && name.rfind("hxm", 0) != 0)) continue;
      char* end = nullptr;
      const long pid = std::strtol(name.c_str() + 3, &end, 10);
      if (end == nullptr || *end != '\0' || pid <= 0) continue;
      if (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) ip({"netns", "del", name});
    }
  }

  std::string robot_, monitor_, robot_if_, monitor_if_;
};

}  // namespace hexapod::interop_test
