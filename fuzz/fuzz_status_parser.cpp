// Fuzzes the Dynamixel packet parser as the host uses it (status packets, with and without an
// expected ID and length) and as the emulator uses it (instruction packets into the virtual
// servos). Invariants are checked with __builtin_trap so that libFuzzer reports them.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "hexapod/protocol/packet_parser.hpp"
#include "hexapod/emulator/servo_bus_emulator.hpp"

namespace dx = hexapod::dynamixel;

namespace {
void check(bool ok) {
  if (!ok) __builtin_trap();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  // First byte: chunk size of the simulated UART reads; second: expected ID (0xFF: any).
  const std::size_t chunk = 1 + data[0] % 64;
  const int expect_id = data[1] == 0xFF ? dx::PacketParser::kAnyId : data[1];
  data += 2;
  size -= 2;

  dx::PacketParser host(52);
  host.expect(expect_id, expect_id == dx::PacketParser::kAnyId ? dx::PacketParser::kAnyLength : 4);
  dx::PacketParser device;
  dx::ServoBusEmulator bus(dx::EmulatorOptions{});
  std::vector<std::uint8_t> out;
  dx::Frame f;
  std::uint64_t frames = 0;
  for (std::size_t i = 0; i < size; i += chunk) {
    const std::size_t n = size - i < chunk ? size - i : chunk;
    host.push(data + i, n);
    while (host.next(f)) {
      ++frames;
      check(f.n_params <= 50);
      if (expect_id != dx::PacketParser::kAnyId) check(f.id == expect_id && f.n_params == 4);
      // What was accepted re-encodes to a packet with a valid checksum.
      dx::Packet p;
      check(dx::build_status(f.id, f.code, f.params.data(), f.n_params, p));
      check(p.size == f.n_params + 6u);
    }
    device.push(data + i, n);
    while (device.next(f)) {
      out.clear();
      const double delay = bus.handle(f, out);
      check(delay >= 0.0 && delay < 0.001);
      check(out.size() <= 2 * 18 * dx::kMaxPacketSize);
      bus.step(0.001);
    }
    check(host.buffered() <= dx::PacketParser::kCapacity);
  }
  check(host.stats().frames == frames);
  return 0;
}
