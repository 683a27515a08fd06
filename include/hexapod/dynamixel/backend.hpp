// The real robot behind hw::HardwareInterface: 18 RX-28/RX-64 servos on a Dynamixel 1.0 bus
// (USB2Dynamixel, RS-485) and a JY-901 IMU on a UART. Each cycle:
//   read():  READ_DATA present position + speed of every servo, one at a time (the RX series
//            has no sync read), plus load/voltage/temperature of one servo round-robin, plus
//            whatever IMU frames arrived;
//   write(): one SYNC_WRITE of all goal positions.
// Every transaction has a bounded timeout and retry count, and a servo that keeps failing is
// only probed now and then, so a dead servo costs at most its budget per cycle.
// Fault policy: overheating or overload (status error bits) makes read() return kFault; the
// caller stops the gait and holds (write() keeps working). The servo's own alarm shutdown
// register (18) may relax that servo regardless. stop() moves to the safe pose at a reduced
// moving speed, then turns torque off.
// Start-up reads each servo's Torque Enable, present position and alarm registers, writes the
// control-table values the backend relies on and reads them back (control_table.cpp).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hexapod/core/model.hpp"
#include "hexapod/dynamixel/serial_port.hpp"
#include "hexapod/hw/hardware.hpp"
#include "hexapod/protocol/packet_parser.hpp"
#include "hexapod/dynamixel/imu_tracker.hpp"
#include "hexapod/servo/config.hpp"
#include "hexapod/servo/units.hpp"

namespace hexapod::dynamixel {

struct DynamixelOptions {
  std::string servo_port;          // e.g. /dev/ttyUSB0 (or the emulator's /dev/pts/N)
  std::string imu_port;            // empty: no IMU, ImuSample.valid stays false
  int servo_baud = 1000000;
  int imu_baud = 115200;
  bool low_latency = true;         // ASYNC_LOW_LATENCY on both ports where supported
  int reply_timeout_us = 4000;     // per attempt: request sent -> complete status packet
  int retries = 1;                 // extra attempts per transaction
  bool allow_partial = false;      // bench work: run with servos missing at start-up
  int status_every = 1;            // cycles between two round-robin load/voltage/temp reads
  int dead_after = 3;              // consecutive failed cycles before a servo is only probed
  int probe_every = 25;            // cycles between two probes of such a servo
  double imu_stale_timeout = 0.2;  // s without an attitude frame -> imu.valid = false
  double imu_rate_hz = 0.0;        // > 0: set the JY-901 output rate at start (FF AA 03)
  bool imu_configure_content = false;  // set output content to acc, gyro, angle, quaternion
  int return_delay_us = -1;        // >= 0: write register 5 (EEPROM) of every servo at start
  std::optional<std::array<double, kJoints>> safe_pose;  // unset: rest pose at rest_height
  double rest_height = 0.05;       // m, body height of the default rest pose
  double stop_speed = 0.6;         // rad/s, joint speed while moving to the safe pose
  double stop_timeout = 3.0;       // s, longest wait for the safe pose before torque off
  servo::ServoControl servo_control;  // written to every servo at start (control_table.cpp)
};

// Achieved bus timing: a cycle is one read() and the write() that follows it.
struct BusMetrics {
  std::uint64_t cycles = 0;
  double bus_time_last = 0.0;      // s spent on the bus in the last complete cycle
  double bus_time_mean = 0.0;
  double bus_time_max = 0.0;
  double period_last = 0.0;        // s between the last two read() calls
  double period_mean = 0.0;
  std::size_t tx_bytes_last = 0;   // bytes sent in the last complete cycle
  std::size_t rx_bytes_last = 0;
  double bytes_per_cycle_mean = 0.0;  // tx + rx
  std::uint64_t transactions = 0;
  std::uint64_t timeouts = 0;      // attempts without a valid reply
  std::uint64_t retries = 0;
  std::uint64_t rejected_writes = 0;  // write() calls refused (NaN or not started)
};

class DynamixelBackend final : public hw::HardwareInterface {
 public:
  DynamixelBackend(const RobotModel& model, DynamixelOptions options);
  ~DynamixelBackend() override;

  hw::HwResult start() override;
  hw::HwResult read(double now, hw::RobotState& out) override;
  hw::HwResult write(const hw::JointTargets& targets) override;
  void stop() override;
  void diagnostics(std::vector<hw::DiagStatus>& out) const override;
  const char* name() const override { return "dynamixel"; }

  const BusMetrics& metrics() const { return metrics_; }
  // Joints whose servo did not answer the start-up ping ("FL1_coxa (id 1)").
  const std::vector<std::string>& missing() const { return missing_; }
  // Why the last call failed, in words.
  const std::string& last_error() const { return last_error_; }
  // Whether any servo has torque on, as read at start or last written.
  bool torque_on() const;
  // start() read Torque Enable on at least one servo (a gateway that ended without relaxing them).
  bool torque_found_on() const override { return torque_found_; }
  const std::optional<std::array<double, kJoints>>& safe_pose() const { return safe_pose_; }

 private:
  enum class Tx { kOk, kTimeout, kCorrupt, kClosed };
  struct Servo;

  Tx transact(Servo& s, const Packet& request, int n_params, Frame& reply);
  Tx send(const Packet& p);
  bool read_positions(hw::RobotState& out, hw::HwResult& worst);
  void read_round_robin(hw::HwResult& worst);
  hw::HwResult open_imu();  // imu_link.cpp; closes the ports on failure
  hw::HwResult read_imu(double now, hw::RobotState& out);
  Tx sync_write_words(std::uint8_t address, const std::array<std::uint16_t, kJoints>& values);
  Tx sync_write_byte(std::uint8_t address, std::uint8_t value);
  void note_error_bits(Servo& s, std::uint8_t error);
  bool all_torque_on() const;
  void set_torque(bool on);
  void close_cycle();
  void close_ports();
  // control_table.cpp: reads torque, position, alarms; writes and reads back; closes the ports on failure.
  hw::HwResult write_control_table();

  RobotModel model_;
  DynamixelOptions options_;
  std::optional<std::array<double, kJoints>> safe_pose_;
  std::unique_ptr<serial::SerialPort> bus_;
  std::unique_ptr<serial::SerialPort> imu_port_;
  PacketParser parser_{52};  // status packets of the RX series: at most 50 params
  wit::WitParser wit_parser_;
  wit::ImuTracker imu_;
  std::vector<Servo> servos_;  // robot joint order
  std::vector<std::string> missing_;
  std::string last_error_;
  bool started_ = false;
  bool torque_found_ = false;
  bool imu_closed_ = false;
  bool write_failed_ = false;  // the last goal (or torque) SYNC_WRITE timed out
  std::size_t round_robin_ = 0;
  std::uint64_t cycle_ = 0;
  hw::RobotState last_;
  BusMetrics metrics_;
  // current cycle bookkeeping
  double cycle_bus_time_ = 0.0;
  std::uint64_t cycle_tx0_ = 0;
  std::uint64_t cycle_rx0_ = 0;
  double last_read_start_ = -1.0;
  bool cycle_open_ = false;
};

// The factory the gateway uses (--backend dynamixel).
std::unique_ptr<DynamixelBackend> make_dynamixel_backend(const RobotModel& model,
                                                         const DynamixelOptions& options);

}  // namespace hexapod::dynamixel
