// hexapod_servo_emulator: a Dynamixel 1.0 bus of virtual RX servos on a pseudo-terminal.
// Prints the /dev/pts path on the first line of stdout, then serves until SIGINT/SIGTERM or
// --duration. --log FILE gets one line per SYNC_WRITE / WRITE_DATA that reached the servos.
#include <poll.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <thread>

#include "hexapod/protocol/packet_parser.hpp"
#include "hexapod/emulator/servo_bus_emulator.hpp"
#include "pty.hpp"

namespace {

// A whole decimal number, nothing else.
bool parse_int(const std::string& text, int& value) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (errno != 0 || *end != '\0' || v < 0 || v > 253) return false;
  value = static_cast<int>(v);
  return true;
}

// "1-18", "1,2,5", "1-3,7".
bool parse_ids(const std::string& text, std::vector<int>& ids, std::string& error) {
  std::size_t pos = 0;
  for (;;) {
    const std::size_t comma = text.find(',', pos);
    const std::string item = text.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    const std::size_t dash = item.find('-');
    int a = 0, b = 0;
    const bool ok = dash == std::string::npos
                        ? parse_int(item, a) && parse_int(item, b)
                        : parse_int(item.substr(0, dash), a) && parse_int(item.substr(dash + 1), b);
    if (!ok || a > b) {
      error = "bad item '" + item + "' (want N or N-M with IDs in 0..253)";
      return false;
    }
    for (int i = a; i <= b; ++i) ids.push_back(i);
    if (comma == std::string::npos) return true;
    pos = comma + 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  using namespace hexapod;
  dynamixel::EmulatorOptions opt;
  std::string ids_text = "1-18", log_path, link;
  std::vector<std::string> error_specs;
  double duration = 0.0;
  int return_delay = opt.return_delay;
  int initial = opt.initial_position;
  CLI::App app{"Emulated Dynamixel 1.0 bus: virtual RX-28/RX-64 servos on a pseudo-terminal.\n"
               "Prints the /dev/pts path on the first line of stdout."};
  app.add_option("--ids", ids_text, "servo IDs, e.g. 1-18 or 1,2,5-7")->capture_default_str();
  app.add_option("--silent", opt.silent, "ID of a servo that never answers (repeatable)");
  double silent_after = 0.0;
  app.add_option("--silent-after", silent_after, "the --silent servos answer until this many seconds have passed "
                 "(then the line 'silent: IDS' goes to stdout)");
  app.add_option("--error", error_specs, "ID:BITS error bits in every status of that servo, e.g. 14:0x20 (overload)");
  double error_after = 0.0, error_until = 0.0;
  app.add_option("--error-after", error_after, "the --error bits appear only after this many seconds (a fault while walking)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--error-until", error_until, "the --error bits disappear after this many seconds (0: never)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--corrupt-rate", opt.corrupt_rate, "probability that a sent byte is randomised")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--return-delay", return_delay, "register 5 at power-up, 2 us per unit (factory 250)")
      ->check(CLI::Range(0, 254))->capture_default_str();
  app.add_option("--max-speed-dps", opt.max_speed_dps, "no-load speed, deg/s")->capture_default_str();
  app.add_option("--backlash-deg", opt.backlash_deg, "gear backlash of every servo, deg (chosen default, see hexapod/servo/position_loop.hpp)")
      ->check(CLI::Range(0.0, 10.0))->capture_default_str();
  app.add_option("--initial", initial, "initial present position, units")->check(CLI::Range(0, 1023))->capture_default_str();
  app.add_option("--seed", opt.seed, "random seed for corruption");
  std::vector<std::string> stuck_specs;
  app.add_option("--stuck", stuck_specs,
                 "ID:ADDR:VALUE a register that keeps VALUE whatever is written, the write acknowledged (repeatable), "
                 "e.g. 5:18:0 (alarm shutdown)");
  app.add_flag("--torque-on", opt.torque_on, "servos start with torque on (the bus a crashed gateway left)");
  app.add_option("--log", log_path, "append one line per SYNC_WRITE / WRITE_DATA");
  app.add_option("--link", link, "also make this symlink to the pty");
  app.add_option("--duration", duration, "exit after this many seconds (0: run until signalled)");
  int realtime = 0;
  app.add_option("--realtime", realtime, "SCHED_FIFO priority (0: normal scheduling); above the services' so a loaded host does not delay the device")
      ->check(CLI::Range(0, 99))->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  if (realtime > 0 && !emulator::try_realtime(realtime))
    std::cerr << "hexapod_servo_emulator: SCHED_FIFO " << realtime << " refused, running with normal scheduling\n";

  std::string error;
  std::vector<int> ids;
  if (!parse_ids(ids_text, ids, error)) {
    std::cerr << "hexapod_servo_emulator: --ids: " << error << "\n";
    return 2;
  }
  opt.ids = ids;
  std::vector<int> dying;
  if (silent_after > 0.0) std::swap(dying, opt.silent);  // alive at first
  for (const auto& spec : error_specs) {
    unsigned id = 0;
    int bits = -1;
    if (std::sscanf(spec.c_str(), "%u:%i", &id, &bits) != 2 || bits < 0 || bits > 0xFF) {
      std::cerr << "hexapod_servo_emulator: --error '" << spec << "' is not ID:BITS\n";
      return 2;
    }
    opt.errors[static_cast<int>(id)] = static_cast<std::uint8_t>(bits);
  }
  for (const auto& spec : stuck_specs) {
    unsigned id = 0, address = 0;
    int value = -1;
    if (std::sscanf(spec.c_str(), "%u:%u:%i", &id, &address, &value) != 3 || address >= dynamixel::reg::kTableSize ||
        value < 0 || value > 0xFF) {
      std::cerr << "hexapod_servo_emulator: --stuck '" << spec << "' is not ID:ADDR:VALUE (ADDR 0..49, VALUE 0..255)\n";
      return 2;
    }
    opt.stuck[{static_cast<int>(id), static_cast<int>(address)}] = static_cast<std::uint8_t>(value);
  }
  if (error_until > 0.0 && error_until <= error_after) {
    std::cerr << "hexapod_servo_emulator: --error-until must come after --error-after\n";
    return 2;
  }
  std::map<int, std::uint8_t> pending_errors;  // applied at --error-after
  if (error_after > 0.0) std::swap(pending_errors, opt.errors);
  opt.return_delay = static_cast<std::uint8_t>(return_delay);
  opt.initial_position = static_cast<std::uint16_t>(initial);

  std::FILE* log = nullptr;
  emulator::Pty pty;
  if (const int rc = emulator::start_device("hexapod_servo_emulator", log_path, link, log, pty); rc != 0) return rc;
  dynamixel::ServoBusEmulator bus(opt);
  const double t_start = emulator::now_s();
  if (log != nullptr) {
    bus.on_write = [log, t_start](const std::string& line) {
      std::fprintf(log, "%.6f %s\n", emulator::now_s() - t_start, line.c_str());
      std::fflush(log);
    };
  }
  std::cout << pty.path << std::endl;

  dynamixel::PacketParser parser;  // instruction packets: any ID, any length
  dynamixel::Frame frame;
  std::vector<std::uint8_t> out;
  double last = emulator::now_s();
  while (emulator::g_stop == 0) {
    if (duration > 0.0 && emulator::now_s() - t_start > duration) break;
    pollfd p{pty.master, POLLIN, 0};
    const int r = ::poll(&p, 1, 2);
    const double now = emulator::now_s();
    if (!dying.empty() && now - t_start > silent_after) {
      std::string silenced;
      for (int id : dying) {
        if (auto* s = bus.find(id)) s->silent = true;
        silenced += (silenced.empty() ? "" : ",") + std::to_string(id);
      }
      std::cout << "silent: " << silenced << std::endl;  // a test waits for this line, not for a time
      dying.clear();
    }
    if (!pending_errors.empty() && now - t_start > error_after) {
      for (const auto& [id, bits] : pending_errors) {
        if (auto* s = bus.find(id)) s->forced_error = bits;
      }
      opt.errors = pending_errors;
      pending_errors.clear();
    }
    if (error_until > 0.0 && !opt.errors.empty() && now - t_start > error_until) {
      for (const auto& [id, bits] : opt.errors) {
        if (auto* s = bus.find(id)) s->forced_error = 0;
      }
      opt.errors.clear();
    }
    bus.step(now - last);
    last = now;
    if (r <= 0 || (p.revents & POLLIN) == 0) continue;
    std::uint8_t buf[512];
    const ssize_t n = ::read(pty.master, buf, sizeof buf);
    if (n <= 0) continue;
    parser.push(buf, static_cast<std::size_t>(n));
    while (parser.next(frame)) {
      out.clear();
      const double delay = bus.handle(frame, out);
      if (out.empty()) continue;
      if (delay > 0.0) std::this_thread::sleep_for(std::chrono::duration<double>(delay));
      emulator::write_master(pty.master, out.data(), out.size(), 100);
    }
  }
  const auto& st = parser.stats();
  std::cerr << "hexapod_servo_emulator: " << st.frames << " instruction packets, " << st.checksum_errors
            << " checksum errors, " << bus.corrupted_bytes() << " bytes corrupted on purpose\n";
  if (log != nullptr) std::fclose(log);
  return 0;
}
