// Bus cycle against the emulated robot on a pty (read of 18 positions + round-robin status +
// one SYNC_WRITE), and parser throughput. On a pty the baud rate is ignored: the cycle figure
// is the software and kernel cost, the floor under the wire time of the budget in docs/hardware.md.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "process.hpp"
#include "hexapod/dynamixel/backend.hpp"
#include "hexapod/protocol/packet_parser.hpp"
#include "hexapod/dynamixel/imu_tracker.hpp"
#include "hexapod/protocol/wit.hpp"

namespace dx = hexapod::dynamixel;

static void BM_BusCycleAgainstEmulator(benchmark::State& state) {
  hexapod::test::PipedChild emu({HEXAPOD_SERVO_EMULATOR, "--return-delay", "0"});
  const std::string port = emu.read_line(std::chrono::milliseconds(3000));
  const auto model = hexapod::load_robot_model(HEXAPOD_CONFIG_DIR "/robot.yaml");
  dx::DynamixelOptions o;
  o.servo_port = port;
  o.reply_timeout_us = 20000;
  auto backend = dx::make_dynamixel_backend(model, o);
  if (backend->start() != hexapod::hw::HwResult::kOk) {
    state.SkipWithError(backend->last_error().c_str());
    return;
  }
  hexapod::hw::RobotState st;
  hexapod::hw::JointTargets t;
  for (auto _ : state) {
    benchmark::DoNotOptimize(backend->read(0.0, st));
    benchmark::DoNotOptimize(backend->write(t));
  }
  backend->read(0.0, st);  // closes the last cycle's byte count
  state.counters["tx_bytes"] = static_cast<double>(backend->metrics().tx_bytes_last);
  state.counters["rx_bytes"] = static_cast<double>(backend->metrics().rx_bytes_last);
  state.counters["timeouts"] = static_cast<double>(backend->metrics().timeouts);
  backend.reset();
}
BENCHMARK(BM_BusCycleAgainstEmulator)->Unit(benchmark::kMillisecond)->UseRealTime();

static void BM_StatusParser(benchmark::State& state) {
  std::vector<std::uint8_t> stream;
  for (int k = 0; k < 1000; ++k) {
    const std::uint8_t p[4] = {static_cast<std::uint8_t>(k), 2, 0, 0};
    dx::Packet pk;
    dx::build_status(static_cast<std::uint8_t>(1 + k % 18), 0, p, 4, pk);
    stream.insert(stream.end(), pk.bytes.begin(), pk.bytes.begin() + static_cast<long>(pk.size));
  }
  dx::PacketParser parser(52);
  dx::Frame f;
  for (auto _ : state) {
    for (std::size_t i = 0; i < stream.size(); i += 64) {
      parser.push(stream.data() + i, std::min<std::size_t>(64, stream.size() - i));
      while (parser.next(f)) benchmark::DoNotOptimize(f.params[0]);
    }
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * stream.size()));
}
BENCHMARK(BM_StatusParser);

static void BM_WitParser(benchmark::State& state) {
  std::vector<std::uint8_t> stream;
  for (int k = 0; k < 1000; ++k) {
    const auto f = hexapod::wit::encode(hexapod::wit::FrameType::kAngle, {static_cast<std::int16_t>(k), 1, 2, 0});
    stream.insert(stream.end(), f.begin(), f.end());
  }
  hexapod::wit::WitParser parser;
  hexapod::wit::ImuTracker imu;
  hexapod::wit::WitFrame f;
  for (auto _ : state) {
    for (std::size_t i = 0; i < stream.size(); i += 64) {
      parser.push(stream.data() + i, std::min<std::size_t>(64, stream.size() - i));
      while (parser.next(f)) imu.apply(f, 0.0);
    }
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * stream.size()));
}
BENCHMARK(BM_WitParser);

BENCHMARK_MAIN();
