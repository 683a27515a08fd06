// Virtual Dynamixel 1.0 bus for tests: servos holding an RX-28/RX-64 control table, answering
// PING, READ_DATA, WRITE_DATA and SYNC_WRITE as the real ones do (status packet with error
// byte; none for broadcast; range errors for values outside the manual's write ranges;
// instruction errors). Present position follows the servo library's position loop
// (hexapod/servo/position_loop.hpp, the simulator's too) with nothing on the output: towards
// the goal at the no-load speed (or the Moving Speed profile), slower inside the compliance
// slope, stopping within the compliance margin, after taking up the gear backlash. Pure logic
// (no I/O): the executable hexapod_servo_emulator puts it on a pseudo-terminal.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "hexapod/protocol/packet_parser.hpp"
#include "hexapod/protocol/dynamixel.hpp"
#include "hexapod/servo/config.hpp"
#include "hexapod/servo/position_loop.hpp"

namespace hexapod::dynamixel {

struct VirtualServo {
  std::uint8_t id = 1;
  std::array<std::uint8_t, reg::kTableSize> table{};
  double position = kCentre;      // units, continuous; present position is its rounding
  bool silent = false;            // never answers (a dead or unplugged servo)
  std::uint8_t forced_error = 0;  // error bits ORed into every status packet
  servo::MotorSpec motor;         // no-load speed and backlash (stall torque: nominal, no load here)
  servo::LoopState loop;          // the position loop's set-point and gear gap
  static constexpr double kCentre = 512.0;
};

struct EmulatorOptions {
  std::vector<int> ids;                 // default 1..18
  std::vector<int> silent;              // IDs that never answer
  std::map<int, std::uint8_t> errors;   // ID -> error bits in every status packet
  double corrupt_rate = 0.0;            // probability that a sent byte is replaced
  double max_speed_dps = 360.0;         // no-load speed, deg/s (RX-28 at 12 V)
  double backlash_deg = servo::kDefaultBacklashDeg;  // gear play (chosen, see position_loop.hpp)
  std::uint8_t return_delay = 250;      // register 5 at power-up (2 us per unit)
  std::uint16_t initial_position = 512;
  std::uint8_t temperature = 36;        // deg C
  std::uint8_t voltage = 120;           // 0.1 V
  std::uint32_t seed = 1;
  // (ID, address) -> the value that register keeps whatever is written: a servo that acknowledges
  // a write it did not take (a locked EEPROM, a faulty servo).
  std::map<std::pair<int, int>, std::uint8_t> stuck;
  bool torque_on = false;               // Torque Enable 1 from the start: the bus a crashed gateway left
};

class ServoBusEmulator {
 public:
  explicit ServoBusEmulator(const EmulatorOptions& options);

  // One instruction packet in; replies (status packets, already corrupted if asked) appended to
  // out. Returns the return delay (s) the answering servo waits before it sends.
  double handle(const Frame& instruction, std::vector<std::uint8_t>& out);
  // Runs every servo's position loop for dt seconds (in steps of at most 1 ms).
  void step(double dt);

  VirtualServo* find(int id);
  // The registers of the position loop as the servo holds them now.
  static servo::ControlTable control_table(const VirtualServo& s);
  const std::vector<VirtualServo>& servos() const { return servos_; }
  // Called for every SYNC_WRITE and WRITE_DATA that reached a servo: a one-line description.
  std::function<void(const std::string&)> on_write;
  std::uint64_t corrupted_bytes() const { return corrupted_; }

 private:
  void reply(VirtualServo& s, std::uint8_t error, const std::uint8_t* params, std::size_t n,
             std::vector<std::uint8_t>& out);
  std::uint8_t write_table(VirtualServo& s, std::uint8_t address, const std::uint8_t* data, std::size_t n);
  void sync_present(VirtualServo& s);

  std::vector<VirtualServo> servos_;
  EmulatorOptions options_;
  std::mt19937 rng_;
  std::uint64_t corrupted_ = 0;
};

}  // namespace hexapod::dynamixel
