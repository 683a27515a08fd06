// hexapod_imu_emulator: a JY-901 streaming WIT frames for a given attitude on a pseudo-terminal.
// Prints the /dev/pts path on the first line of stdout. Lines "attitude ROLL PITCH YAW" (deg)
// on stdin change the attitude while it runs. FF AA register writes received on the port
// (output rate, content) are applied and, with --log, written to the log.
#include <poll.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <random>
#include <sstream>
#include <vector>

#include "hexapod/core/units.hpp"
#include "hexapod/protocol/wit.hpp"
#include "pty.hpp"

namespace {

constexpr double kDeg = hexapod::kDegToRad;

std::int16_t counts(double value, double scale) {
  const double c = std::round(value / scale);
  return static_cast<std::int16_t>(std::fmax(-32768.0, std::fmin(32767.0, c)));
}

struct Attitude {
  double roll = 0, pitch = 0, yaw = 0;  // deg
};

}  // namespace

int main(int argc, char** argv) {
  using namespace hexapod;
  Attitude att;
  std::vector<double> gyro_dps{0, 0, 0};
  double rate = 100.0, garbage_rate = 0.0, duration = 0.0, temperature = 25.0;
  bool no_quaternion = false;
  std::uint32_t seed = 1;
  std::string link, log_path;
  CLI::App app{"Emulated JY-901 IMU: WIT frames (55 51/52/53/59) for a given attitude on a pseudo-terminal.\n"
               "Prints the /dev/pts path on the first line of stdout; 'attitude R P Y' (deg) on stdin changes it."};
  app.add_option("--roll", att.roll, "roll gamma about X, deg")->capture_default_str();
  app.add_option("--pitch", att.pitch, "pitch beta about Y, deg")->capture_default_str();
  app.add_option("--yaw", att.yaw, "yaw phi about Z, deg")->capture_default_str();
  app.add_option("--gyro", gyro_dps, "angular velocity X Y Z, deg/s")->expected(3);
  app.add_option("--rate", rate, "frame sets per second")->check(CLI::Range(0.1, 1000.0))->capture_default_str();
  app.add_option("--garbage-rate", garbage_rate, "probability per frame of a burst of random bytes before it")
      ->check(CLI::Range(0.0, 1.0));
  app.add_flag("--no-quaternion", no_quaternion, "do not send 55 59 frames");
  app.add_option("--temperature", temperature, "deg C in the acceleration frame");
  app.add_option("--seed", seed, "random seed for garbage");
  app.add_option("--link", link, "also make this symlink to the pty");
  app.add_option("--log", log_path, "append one line per configuration command received");
  double stop_after = 0.0;
  app.add_option("--stop-after", stop_after, "stop sending after this many seconds, keep the port open (0: never); "
                 "then prints 'stopped sending after N frame sets'");
  app.add_option("--duration", duration, "exit after this many seconds (0: run until signalled)");
  int realtime = 0;
  app.add_option("--realtime", realtime, "SCHED_FIFO priority (0: normal scheduling); above the services' so a loaded host does not delay the device")
      ->check(CLI::Range(0, 99))->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  if (realtime > 0 && !emulator::try_realtime(realtime))
    std::cerr << "hexapod_imu_emulator: SCHED_FIFO " << realtime << " refused, running with normal scheduling\n";

  std::FILE* log = nullptr;
  emulator::Pty pty;
  if (const int rc = emulator::start_device("hexapod_imu_emulator", log_path, link, log, pty); rc != 0) return rc;
  std::cout << pty.path << std::endl;

  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_int_distribution<int> byte(0, 255), burst(1, 12);
  std::uint16_t content = wit::cmd::kContentAcc | wit::cmd::kContentGyro | wit::cmd::kContentAngle |
                          (no_quaternion ? 0 : wit::cmd::kContentQuaternion);
  const double t_start = emulator::now_s();
  double next_send = t_start;
  bool stdin_open = true;
  std::string stdin_line;
  std::vector<std::uint8_t> cmd_buf;
  std::uint64_t sent = 0;
  bool announced_stop = false;
  while (emulator::g_stop == 0) {
    const double now = emulator::now_s();
    if (duration > 0.0 && now - t_start > duration) break;
    const bool silent = stop_after > 0.0 && now - t_start > stop_after;
    if (silent && !announced_stop) {
      std::cout << "stopped sending after " << sent << " frame sets" << std::endl;  // a test waits for this line
      announced_stop = true;
    }
    if (silent) next_send = now + 1.0 / rate;
    if (now >= next_send) {
      next_send += 1.0 / rate;
      if (next_send < now) next_send = now + 1.0 / rate;  // fell behind: do not burst
      const double r = att.roll * kDeg, p = att.pitch * kDeg, y = att.yaw * kDeg;
      // Accelerometer at rest: the reaction to gravity in the body frame, R^T (0, 0, g).
      const double g = wit::kGravity;
      std::vector<std::array<std::uint8_t, wit::kFrameSize>> frames;
      if ((content & wit::cmd::kContentAcc) != 0)
        frames.push_back(wit::encode(wit::FrameType::kAcceleration,
                                     {counts(-std::sin(p) * g, wit::kAccelScale),
                                      counts(std::sin(r) * std::cos(p) * g, wit::kAccelScale),
                                      counts(std::cos(r) * std::cos(p) * g, wit::kAccelScale),
                                      static_cast<std::int16_t>(std::lround(temperature * 100))}));
      if ((content & wit::cmd::kContentGyro) != 0)
        frames.push_back(wit::encode(wit::FrameType::kAngularVelocity,
                                     {counts(gyro_dps[0] * kDeg, wit::kGyroScale), counts(gyro_dps[1] * kDeg, wit::kGyroScale),
                                      counts(gyro_dps[2] * kDeg, wit::kGyroScale), 0}));
      if ((content & wit::cmd::kContentAngle) != 0)
        frames.push_back(wit::encode(wit::FrameType::kAngle,
                                     {counts(r, wit::kAngleScale), counts(p, wit::kAngleScale),
                                      counts(y, wit::kAngleScale), 0}));
      if ((content & wit::cmd::kContentQuaternion) != 0) {
        const double cr = std::cos(r / 2), sr = std::sin(r / 2), cp = std::cos(p / 2), sp = std::sin(p / 2);
        const double cy = std::cos(y / 2), sy = std::sin(y / 2);
        frames.push_back(wit::encode(wit::FrameType::kQuaternion,
                                     {counts(cr * cp * cy + sr * sp * sy, wit::kQuatScale),
                                      counts(sr * cp * cy - cr * sp * sy, wit::kQuatScale),
                                      counts(cr * sp * cy + sr * cp * sy, wit::kQuatScale),
                                      counts(cr * cp * sy - sr * sp * cy, wit::kQuatScale)}));
      }
      std::vector<std::uint8_t> out;
      for (const auto& f : frames) {
        if (garbage_rate > 0.0 && u(rng) < garbage_rate) {
          const int n = burst(rng);
          for (int i = 0; i < n; ++i) out.push_back(static_cast<std::uint8_t>(byte(rng)));
        }
        out.insert(out.end(), f.begin(), f.end());
      }
      // Nobody reading: the pty buffer fills and frames are dropped, as on a real UART.
      emulator::write_master(pty.master, out.data(), out.size(), 0);
      ++sent;
    }
    pollfd fds[2] = {{pty.master, POLLIN, 0}, {stdin_open ? 0 : -1, POLLIN, 0}};
    const int wait_ms = std::max(0, static_cast<int>((next_send - emulator::now_s()) * 1000));
    if (::poll(fds, 2, wait_ms) <= 0) continue;
    if ((fds[0].revents & POLLIN) != 0) {
      std::uint8_t buf[256];
      const ssize_t n = ::read(pty.master, buf, sizeof buf);
      for (ssize_t i = 0; i < n; ++i) cmd_buf.push_back(buf[i]);
      // Configuration commands: FF AA REG LO HI.
      while (cmd_buf.size() >= 5) {
        if (cmd_buf[0] != 0xFF || cmd_buf[1] != 0xAA) {
          cmd_buf.erase(cmd_buf.begin());
          continue;
        }
        const std::uint8_t reg = cmd_buf[2];
        const auto value = static_cast<std::uint16_t>(cmd_buf[3] | (cmd_buf[4] << 8));
        cmd_buf.erase(cmd_buf.begin(), cmd_buf.begin() + 5);
        if (reg == wit::cmd::kRrate && wit::rate_from_code(value) > 0.0) rate = wit::rate_from_code(value);
        if (reg == wit::cmd::kRsw) content = value;
        if (log != nullptr) {
          std::fprintf(log, "%.6f config reg 0x%02X value 0x%04X\n", emulator::now_s() - t_start, reg, value);
          std::fflush(log);
        }
      }
    }
    if (stdin_open && (fds[1].revents & (POLLIN | POLLHUP)) != 0) {
      char buf[256];
      const ssize_t n = ::read(0, buf, sizeof buf);
      if (n <= 0) {
        stdin_open = false;
        continue;
      }
      stdin_line.append(buf, static_cast<std::size_t>(n));
      std::size_t nl;
      while ((nl = stdin_line.find('\n')) != std::string::npos) {
        std::istringstream in(stdin_line.substr(0, nl));
        stdin_line.erase(0, nl + 1);
        std::string word;
        Attitude a;
        if (in >> word >> a.roll >> a.pitch >> a.yaw && word == "attitude") {
          att = a;
        } else {
          std::cerr << "hexapod_imu_emulator: ignored stdin line (want 'attitude R P Y')\n";
        }
      }
    }
  }
  std::cerr << "hexapod_imu_emulator: " << sent << " frame sets sent\n";
  if (log != nullptr) std::fclose(log);
  return 0;
}
