// Fixture of the emulated-robot system test: both emulators on ptys (child_process.hpp reads
// the /dev/pts path they print), hexapod_gateway --backend dynamixel and hexapod_control as real
// processes on a random DDS domain (process.hpp), and a DDS participant for the test itself.
#pragma once

#include <signal.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "hexapod/core/model.hpp"
#include "hexapod/dds/context.hpp"
#include "hexapod/dds/profiles.hpp"
#include "process.hpp"
#include "servo_log.hpp"
#include "settle.hpp"

namespace hexapod::test {

class SystemFixture : public ::testing::Test {
 protected:
  static constexpr int kPeriodMs = 40;  // see service_args()

  void SetUp() override {
    model_ = load_robot_model(HEXAPOD_CONFIG_DIR "/robot.yaml");
    setenv("ROS_DOMAIN_ID", std::to_string(dds::test::random_domain()).c_str(), 1);
    dds::ContextOptions o;
    o.qos_file = HEXAPOD_DEFAULT_QOS_FILE;
    o.participant_profile = "hexapod_participant_loopback";
    o.deadline_scale = kPeriodMs / 20.0;  // as the services' --period-ms does: deadlines must match
    ctx_ = std::make_unique<dds::Context>(o);
  }
  void TearDown() override {  // SIGTERM first: a killed Fast DDS process leaves /dev/shm files
    for (auto* c : {control_.get(), gateway_.get()}) {
      if (c == nullptr || !c->running()) continue;
      c->signal(SIGTERM);
      c->wait(std::chrono::seconds(10));
    }
    std::remove(servo_log().c_str());
  }

  static std::string bin(const char* name) { return std::string(HEXAPOD_BIN_DIR) + "/" + name; }
  std::string servo_log() const { return dds::test::temp_path("servo_goals.log"); }

  void start_emulators(std::vector<std::string> servo_extra = {}, std::vector<std::string> imu_extra = {}) {
    std::remove(servo_log().c_str());
    std::vector<std::string> s{HEXAPOD_SERVO_EMULATOR, "--log", servo_log(), "--return-delay", "5", "--realtime", "60"};
    s.insert(s.end(), servo_extra.begin(), servo_extra.end());
    servos_ = std::make_unique<hexapod::test::PipedChild>(s);
    servo_pty_ = servos_->read_line(std::chrono::milliseconds(5000));
    ASSERT_EQ(servo_pty_.rfind("/dev/pts/", 0), 0u) << "servo emulator printed '" << servo_pty_ << "'";
    std::vector<std::string> i{HEXAPOD_IMU_EMULATOR, "--rate", "100", "--realtime", "60"};
    i.insert(i.end(), imu_extra.begin(), imu_extra.end());
    imu_ = std::make_unique<hexapod::test::PipedChild>(i);
    imu_pty_ = imu_->read_line(std::chrono::milliseconds(5000));
    ASSERT_EQ(imu_pty_.rfind("/dev/pts/", 0), 0u) << "imu emulator printed '" << imu_pty_ << "'";
  }
  std::vector<std::string> common_args(const char* exe) const {
    return {bin(exe), "--profile", "hexapod_participant_loopback", "--log-level", "warn"};
  }
  // 40 ms (25 Hz): the rate docs/hardware.md gives for the real bus, and room for the emulator,
  // a process of its own that 19 transactions per cycle wait for on two loaded CI cores.
  std::vector<std::string> service_args(const char* exe) const {
    auto a = common_args(exe);
    a.insert(a.end(), {"--period-ms", std::to_string(kPeriodMs)});
    return a;
  }
  void start_gateway(std::vector<std::string> extra = {}) {
    auto a = service_args("hexapod_gateway");
    // 20 ms per attempt: generous, the emulator shares two loaded CI cores with everything else.
    a.insert(a.end(), {"--backend", "dynamixel", "--servo-port", servo_pty_, "--imu-port", imu_pty_,
                       "--reply-timeout-us", "20000"});
    a.insert(a.end(), extra.begin(), extra.end());
    // Real hardware needs --secure or, on purpose, --insecure (the emulated robot of most tests).
    if (std::find(extra.begin(), extra.end(), "--secure") == extra.end() && std::find(extra.begin(), extra.end(), "--no-insecure") == extra.end())
      a.push_back("--insecure");
    a.erase(std::remove(a.begin(), a.end(), std::string("--no-insecure")), a.end());
    gateway_ = std::make_unique<dds::test::Child>(a, dds::test::temp_path("gateway.err"), dds::test::temp_path("gateway.out"));
  }
  void start_control() {
    control_ = std::make_unique<dds::test::Child>(service_args("hexapod_control"), dds::test::temp_path("control.err"),
                                                  dds::test::temp_path("control.out"));
  }
  // What the gateway logged (spdlog writes to stdout) and printed on stderr.
  std::string gateway_output() const { return gateway_->stdout_text() + gateway_->stderr_text(); }
  void start_robot(std::vector<std::string> servo_extra = {}, std::vector<std::string> imu_extra = {}, bool control = true) {
    start_emulators(std::move(servo_extra), std::move(imu_extra));
    if (HasFatalFailure()) return;
    start_gateway();
    if (control) start_control();
  }
  // Runs hexapod_cmd to completion; its exit code, its output in *out.
  int cmd(std::vector<std::string> args, std::string* out = nullptr) {
    auto argv = common_args("hexapod_cmd");
    argv.insert(argv.begin() + 1, args.begin(), args.end());
    dds::test::Child c(argv, dds::test::temp_path("cmd.err"), dds::test::temp_path("cmd.out"));
    const auto rc = c.wait(std::chrono::seconds(20));
    if (out != nullptr) *out = c.stderr_text() + c.stdout_text();
    return rc.value_or(-1);
  }

  // stand, retried while the control service still waits for its first valid IMU sample (the
  // JY-901 emulator's first frames can come after the first joint states); other refusals fail.
  int stand_when_ready() {
    std::string why;
    int rc = -1;
    for (int attempt = 0; attempt < 10; ++attempt) {
      rc = cmd({"stand", "--controller", "none"}, &why);
      if (rc == 0 || why.find("sensor data missing") == std::string::npos) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
    }
    EXPECT_EQ(rc, 0) << why;
    return rc;
  }

  // Waits until the joints are at rest (the stand-up has no "done" signal): within one encoder
  // count (300 deg / 1024 = 5.1 mrad) for 300 ms, at most 15 s.
  bool joints_at_rest() {
    auto states = ctx_->create_reader<sensor_msgs::msg::JointState>(dds::topics::kJointStates,
                                                                    dds::profiles::kSensorStream.reader);
    return wait_until_joints_still<sensor_msgs::msg::JointState>(states, 0.0052, std::chrono::milliseconds(300),
                                                                 std::chrono::seconds(15));
  }

  RobotModel model_;
  std::unique_ptr<dds::Context> ctx_;
  std::string servo_pty_, imu_pty_;
  std::unique_ptr<hexapod::test::PipedChild> servos_, imu_;
  std::unique_ptr<dds::test::Child> gateway_, control_;
};

}  // namespace hexapod::test
