// The robot's services (hexapod_gateway --backend loopback, hexapod_control) as real processes,
// optionally inside a network namespace, for the interoperability tests.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "hexapod/core/model.hpp"
#include "process.hpp"

namespace hexapod::interop_test {

using dds::test::Child;

inline std::string bin(const std::string& name) { return std::string(HEXAPOD_BIN_DIR) + "/" + name; }

// argv prefixed with `ip netns exec NETNS` when netns is not empty (ip execs the command, so the
// Child's pid is the command's own).
inline std::vector<std::string> in_netns(const std::string& netns, std::vector<std::string> argv) {
  if (netns.empty()) return argv;
  argv.insert(argv.begin(), {HEXAPOD_IP, "netns", "exec", netns});
  return argv;
}

struct RobotOptions {
  std::string ros_namespace = "hexapod";
  std::string profile = "hexapod_participant_loopback";
  std::string qos_file;  // empty: the services' default
  std::string netns;     // empty: this namespace
  std::vector<std::string> backend{"--backend", "loopback"};  // the gateway's backend and its options
};

// Common service options: participant profile, QoS file, namespace.
inline std::vector<std::string> service_args(const std::string& exe, const RobotOptions& o) {
  std::vector<std::string> a{bin(exe), "--profile", o.profile, "--namespace", o.ros_namespace, "--log-level", "warn"};
  if (!o.qos_file.empty()) a.insert(a.end(), {"--qos", o.qos_file});
  return a;
}

class RobotProcesses {
 public:
  explicit RobotProcesses(RobotOptions o) : o_(std::move(o)) {
    auto g = service_args("hexapod_gateway", o_);
    g.insert(g.end(), o_.backend.begin(), o_.backend.end());
    g.insert(g.end(), {"--safe-timeout", "0.5"});
    std::string file = o_.ros_namespace;  // a namespace may hold '/': not in a file name
    for (char& c : file) c = c == '/' ? '_' : c;
    gateway_ = std::make_unique<Child>(in_netns(o_.netns, g), dds::test::temp_path(file + "_gateway.err"));
    control_ = std::make_unique<Child>(in_netns(o_.netns, service_args("hexapod_control", o_)),
                                       dds::test::temp_path(file + "_control.err"));
  }
  bool running() { return gateway_->running() && control_->running(); }
  pid_t gateway_pid() const { return gateway_->pid(); }
  pid_t control_pid() const { return control_->pid(); }
  std::string logs() const { return "gateway: " + gateway_->stderr_text() + "\ncontrol: " + control_->stderr_text(); }
  const RobotOptions& options() const { return o_; }

 private:
  RobotOptions o_;
  std::unique_ptr<Child> gateway_, control_;
};

// RobotModel::joint_names() of the default description, comma-separated (hexapod_cyclone_client).
inline std::string joint_names_csv() {
  std::string csv;
  for (const auto& n : load_robot_model(HEXAPOD_DEFAULT_ROBOT_FILE).joint_names()) csv += (csv.empty() ? "" : ",") + n;
  return csv;
}

}  // namespace hexapod::interop_test
