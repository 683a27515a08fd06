// Starts hexapod_gateway and hexapod_control as real processes on a domain of their own and
// gives the test a DDS participant of its own (the loopback profile) to watch and command them.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <mutex>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "hexapod/dds/context.hpp"
#include "hexapod/dds/ros_time.hpp"
#include "process.hpp"

namespace hexapod::system_test {

using dds::test::Child;
using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;
namespace topics = dds::topics;
namespace profiles = dds::profiles;

inline std::string bin(const char* name) { return std::string(HEXAPOD_BIN_DIR) + "/" + name; }

class RobotFixture : public ::testing::Test {
 protected:
  ~RobotFixture() override {
    {
      std::lock_guard<std::mutex> lock(renew_mutex_);
      renew_stop_ = true;
    }
    renew_cv_.notify_all();
    if (renewer_.joinable()) renewer_.join();
  }

  void SetUp() override {
    domain_ = dds::test::random_domain();
    setenv("ROS_DOMAIN_ID", std::to_string(domain_).c_str(), 1);
    dds::ContextOptions o;
    o.qos_file = HEXAPOD_DEFAULT_QOS_FILE;
    o.participant_profile = profile_;
    ctx_ = std::make_unique<dds::Context>(o);
  }

  std::vector<std::string> common_args(const char* exe) const {
    return {bin(exe), "--profile", profile_, "--log-level", "warn"};
  }

  void start_gateway(std::vector<std::string> extra = {}) {
    auto args = common_args("hexapod_gateway");
    args.insert(args.end(), {"--backend", "loopback", "--safe-timeout", safe_timeout_});
    args.insert(args.end(), extra.begin(), extra.end());
    gateway_ = std::make_unique<Child>(args, dds::test::temp_path("gateway.err"));
  }
  void start_control(std::vector<std::string> extra = {}) {
    auto args = common_args("hexapod_control");
    args.insert(args.end(), extra.begin(), extra.end());
    control_ = std::make_unique<Child>(args, dds::test::temp_path("control.err"));
  }

  // Runs hexapod_cmd to completion; returns its exit code, stderr in *err.
  int cmd(std::vector<std::string> args, std::string* err = nullptr) {
    auto argv = common_args("hexapod_cmd");
    argv.insert(argv.begin() + 1, args.begin(), args.end());
    Child c(argv, dds::test::temp_path("cmd.err"), dds::test::temp_path("cmd.out"));
    const auto rc = c.wait(std::chrono::seconds(20));
    if (err != nullptr) *err = c.stderr_text() + c.stdout_text();
    return rc.value_or(-1);
  }

  // STAND through hexapod_cmd, sent again while the control service still waits for its first
  // sensor data (a fresh start: "sensor data missing"), at most 10 s; any other refusal is final.
  // Returns hexapod_cmd's last exit code; its output in *err.
  int stand_when_ready(std::string* err = nullptr) {
    std::string why;
    int rc = -1;
    for (const auto end = Clock::now() + std::chrono::seconds(10); Clock::now() < end;) {
      rc = cmd({"stand"}, &why);
      if (rc == 0 || why.find("sensor data missing") == std::string::npos) break;
      std::this_thread::sleep_for(milliseconds(50));
    }
    if (err != nullptr) *err = why;
    return rc;
  }

  // A GaitCommand from the test's own participant (no process start-up, unlike cmd()) and the
  // control service's verdict: (accepted, reason), nullopt when none came within the timeout.
  using Verdict = std::optional<std::pair<bool, std::string>>;
  Verdict send_gait(std::uint8_t command, std::uint8_t controller, std::uint32_t id, double period = 1.6,
                    std::chrono::milliseconds timeout = std::chrono::seconds(5)) {
    make_gait_writer();
    const auto end = std::chrono::steady_clock::now() + timeout;
    if (!gait_writer_->wait_for_readers(1, timeout)) return std::nullopt;
    hexapod_msgs::msg::GaitCommand m;
    m.command(command);
    m.controller(controller);
    m.step_length(0.04);
    m.step_height(0.03);
    m.period(period);
    m.command_id(id);
    renew_id_ = 0;  // any command ends the renewals of the last walk
    gait_writer_->write(m);
    hexapod_msgs::msg::GaitState g;
    while (std::chrono::steady_clock::now() < end) {
      while (verdicts_->take_latest(g))
        if (g.last_command_id() == id) {
          if (command == 1 && g.last_command_accepted()) renew(id);
          return std::make_pair(g.last_command_accepted(), g.reason());
        }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return std::nullopt;
  }

  // As an operator's hexapod_cmd walk --for: the accepted walk `id` is renewed (RENEW, its id,
  // a 2 s lease) every 0.5 s until another command goes out, the control refuses a renewal
  // (the walk ended: a fault hold, a restart) or the test ends.
  void renew(std::uint32_t id) {
    renew_id_ = id;
    if (renewer_.joinable()) return;
    renewer_ = std::thread([this] {
      auto states = ctx_->create_reader<hexapod_msgs::msg::GaitState>(topics::kGaitState, profiles::kState.reader);
      hexapod_msgs::msg::GaitState g;
      std::unique_lock<std::mutex> lock(renew_mutex_);
      while (!renew_cv_.wait_for(lock, milliseconds(500), [this] { return renew_stop_; })) {
        std::uint32_t walk = renew_id_;
        while (states.take_latest(g))
          if (walk != 0 && g.last_command_id() == walk && !g.last_command_accepted()) {
            std::uint32_t expected = walk;
            renew_id_.compare_exchange_strong(expected, 0);  // a newer walk's id stays
            walk = 0;
          }
        if (walk == 0) continue;
        hexapod_msgs::msg::GaitCommand m;
        m.command(hexapod_msgs::msg::GaitCommand_Constants::RENEW);
        m.command_id(walk);
        m.lease_duration(2.0);
        gait_writer_->write(m);
      }
    });
  }

  // True once n readers of gait_command (the control service, a recorder ...) have matched.
  bool wait_for_gait_readers(int n, std::chrono::milliseconds timeout = std::chrono::seconds(10)) {
    make_gait_writer();
    return gait_writer_->wait_for_readers(n, timeout);
  }

  // True once the control service's stability says it walks (steps 2-4), within `limit`.
  bool wait_walking(std::chrono::seconds limit = std::chrono::seconds(10)) {
    auto stability = ctx_->create_reader<hexapod_msgs::msg::StabilityState>(topics::kStability, profiles::kState.reader);
    hexapod_msgs::msg::StabilityState s;
    for (const auto end = Clock::now() + limit; Clock::now() < end;) {
      while (stability.take_latest(s))
        if (s.phase() >= 2 && s.phase() <= 4) return true;
      std::this_thread::sleep_for(milliseconds(5));
    }
    return false;
  }

  void make_gait_writer() {
    if (gait_writer_) return;
    gait_writer_ = std::make_unique<dds::Writer<hexapod_msgs::msg::GaitCommand>>(
        ctx_->create_writer<hexapod_msgs::msg::GaitCommand>(dds::topics::kGaitCommand, dds::profiles::kGaitCommand.writer));
    verdicts_ = std::make_unique<dds::Reader<hexapod_msgs::msg::GaitState>>(
        ctx_->create_reader<hexapod_msgs::msg::GaitState>(dds::topics::kGaitState, dds::profiles::kState.reader));
  }

  std::string profile_ = "hexapod_participant_loopback";  // the services' and hexapod_cmd's
  std::string safe_timeout_ = "0.5";                       // the gateway's --safe-timeout, s
  std::uint32_t domain_ = 0;
  std::unique_ptr<dds::Context> ctx_;
  std::unique_ptr<dds::Writer<hexapod_msgs::msg::GaitCommand>> gait_writer_;
  std::unique_ptr<dds::Reader<hexapod_msgs::msg::GaitState>> verdicts_;
  std::unique_ptr<Child> gateway_, control_;
  std::thread renewer_;
  std::atomic<std::uint32_t> renew_id_{0};
  std::mutex renew_mutex_;
  std::condition_variable renew_cv_;
  bool renew_stop_ = false;
};

}  // namespace hexapod::system_test
