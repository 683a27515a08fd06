// Test fixture: the two emulators as real processes on ptys, and a DynamixelBackend on them.
#pragma once

#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <thread>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "process.hpp"
#include "hexapod/dynamixel/backend.hpp"
#include "hexapod/core/model.hpp"
#include "servo_log.hpp"

namespace hexapod::test {

class EmulatedRobot : public ::testing::Test {
 protected:
  void SetUp() override { model_ = load_robot_model(HEXAPOD_CONFIG_DIR "/robot.yaml"); }

  std::string log_path() const {
    return ::testing::TempDir() + "servo_log_" + ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".txt";
  }
  // Starts the servo emulator with extra arguments; returns its pty path.
  std::string start_servos(std::vector<std::string> extra = {}) {
    std::remove(log_path().c_str());
    std::vector<std::string> argv{HEXAPOD_SERVO_EMULATOR, "--log", log_path(), "--return-delay", "5", "--realtime", "60"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    servos_ = std::make_unique<hexapod::test::PipedChild>(argv);
    const std::string path = servos_->read_line(std::chrono::milliseconds(3000));
    EXPECT_EQ(path.rfind("/dev/pts/", 0), 0u) << "servo emulator printed '" << path << "'";
    return path;
  }
  std::string start_imu(std::vector<std::string> extra = {}) {
    std::vector<std::string> argv{HEXAPOD_IMU_EMULATOR, "--realtime", "60"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    imu_ = std::make_unique<hexapod::test::PipedChild>(argv);
    const std::string path = imu_->read_line(std::chrono::milliseconds(3000));
    EXPECT_EQ(path.rfind("/dev/pts/", 0), 0u) << "imu emulator printed '" << path << "'";
    return path;
  }
  dynamixel::DynamixelOptions options(const std::string& servo_port, const std::string& imu_port = "") {
    dynamixel::DynamixelOptions o;
    o.servo_port = servo_port;
    o.imu_port = imu_port;
    o.reply_timeout_us = 50000;  // generous: the emulator shares 2 loaded CI cores
    o.retries = 2;
    o.stop_timeout = 2.0;
    o.stop_speed = 6.0;  // rad/s: the emulated servos reach the rest pose quickly
    return o;
  }
  int joint_of_id(int id) const {
    for (std::size_t k = 0; k < kJoints; ++k) {
      if (model_.joint(k).servo_id == id) return static_cast<int>(k);
    }
    return -1;
  }

  RobotModel model_;
  std::unique_ptr<hexapod::test::PipedChild> servos_;
  std::unique_ptr<hexapod::test::PipedChild> imu_;
};

}  // namespace hexapod::test
