// The servo bus: one transaction at a time with bounded timeout and retries, SYNC_WRITE, the
// per-cycle position and round-robin status reads, and the cycle's bus metrics.
#include "backend_internal.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <thread>
#include <vector>

namespace hexapod::dynamixel {

using hw::DiagLevel;
using hw::DiagStatus;
using hw::HwResult;

DynamixelBackend::Tx DynamixelBackend::send(const Packet& p) {
  const auto st = bus_->write_all(p.data(), p.size, kWriteTimeoutMs);
  if (st == serial::IoStatus::kOk) return Tx::kOk;
  last_error_ = bus_->last_error();
  return st == serial::IoStatus::kClosed ? Tx::kClosed : Tx::kTimeout;
}

DynamixelBackend::Tx DynamixelBackend::transact(Servo& s, const Packet& request, int n_params,
                                                Frame& reply) {
  Tx outcome = Tx::kTimeout;
  for (int attempt = 0; attempt <= options_.retries; ++attempt) {
    if (attempt > 0) metrics_.retries += 1;
    metrics_.transactions += 1;
    const auto before = parser_.stats();
    parser_.reset();
    parser_.expect(s.id, n_params);
    bus_->flush_input();  // a late reply to an earlier attempt must not be taken for this one
    const Tx sent = send(request);
    if (sent == Tx::kClosed) return Tx::kClosed;
    const auto deadline = std::chrono::steady_clock::now() +
                          std::chrono::microseconds(options_.reply_timeout_us);
    bool got_reply = false;
    for (;;) {
      const auto left = std::chrono::duration_cast<std::chrono::microseconds>(
          deadline - std::chrono::steady_clock::now()).count();
      if (left <= 0) break;
      std::array<std::uint8_t, 128> buf{};
      std::size_t got = 0;
      const auto st = bus_->read_some(buf.data(), buf.size(), static_cast<int>((left + 999) / 1000), got);
      if (st == serial::IoStatus::kClosed || st == serial::IoStatus::kError) {
        last_error_ = bus_->last_error();
        return Tx::kClosed;
      }
      if (st == serial::IoStatus::kTimeout) break;
      parser_.push(buf.data(), got);
      if (parser_.next(reply)) {
        got_reply = true;
        break;
      }
    }
    const auto& after = parser_.stats();
    const bool corrupt = after.dropped_packets() != before.dropped_packets() ||
                         after.garbage_bytes != before.garbage_bytes || parser_.buffered() > 0;
    if (corrupt) s.bus_errors += 1;
    if (got_reply) return Tx::kOk;
    metrics_.timeouts += 1;
    s.timeouts += 1;
    outcome = corrupt ? Tx::kCorrupt : Tx::kTimeout;
  }
  return outcome;
}

void DynamixelBackend::note_error_bits(Servo& s, std::uint8_t error) {
  s.error = error;
  s.error_seen |= error;
}

// Validity: a servo that has not answered for dead_after cycles has no position: NaN in the
// state (position and velocity), as ros2_control marks an unknown state value, and read()
// returns kFault while it stays silent, which makes the gateway hold.
bool DynamixelBackend::read_positions(hw::RobotState& out, HwResult& worst) {
  const double unknown = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t k = 0; k < kJoints; ++k) {
    Servo& s = servos_[k];
    if (!s.present) continue;  // allow_partial (bench work): reported at start, never on the bus
    if (s.dead && cycle_ % static_cast<std::uint64_t>(options_.probe_every) != 0) {
      worsen(worst, HwResult::kFault);
      out.position[k] = out.velocity[k] = unknown;
      continue;
    }
    Packet p;
    build_read(s.id, reg::kPresentPosition, 4, p);
    Frame r;
    const Tx tx = transact(s, p, 4, r);
    if (tx == Tx::kClosed) return false;
    if (tx != Tx::kOk) {
      worsen(worst, tx == Tx::kCorrupt ? HwResult::kBusError : HwResult::kTimeout);
      s.failures += 1;
      if (s.failures >= options_.dead_after) {
        s.dead = true;
        worsen(worst, HwResult::kFault);
        out.position[k] = out.velocity[k] = unknown;
      }
      continue;
    }
    s.failures = 0;
    s.dead = false;
    note_error_bits(s, r.code);
    s.position = word(r.params[0], r.params[1]);
    s.speed = word(r.params[2], r.params[3]);
    s.have_position = true;
    out.position[k] = servo::units_to_q(*s.joint, s.position);
    out.velocity[k] = servo::speed_to_dq(*s.joint, s.speed);
  }
  return true;
}

void DynamixelBackend::read_round_robin(HwResult& worst) {
  if (cycle_ % static_cast<std::uint64_t>(options_.status_every) != 0) return;
  for (std::size_t tries = 0; tries < kJoints; ++tries) {
    Servo& s = servos_[round_robin_];
    round_robin_ = (round_robin_ + 1) % kJoints;
    if (!s.present || s.dead) continue;
    Packet p;
    build_read(s.id, reg::kPresentLoad, 4, p);  // load (2), voltage, temperature
    Frame r;
    const Tx tx = transact(s, p, 4, r);
    if (tx == Tx::kClosed) {
      worsen(worst, HwResult::kClosed);
    } else if (tx == Tx::kOk) {
      note_error_bits(s, r.code);
      s.load = word(r.params[0], r.params[1]);
      s.voltage = r.params[2];
      s.temperature = r.params[3];
      s.have_status = true;
    }
    return;
  }
}

void DynamixelBackend::close_cycle() {
  if (!cycle_open_) return;
  cycle_open_ = false;
  const std::uint64_t tx = bus_ ? bus_->bytes_written() - cycle_tx0_ : 0;
  const std::uint64_t rx = bus_ ? bus_->bytes_read() - cycle_rx0_ : 0;
  metrics_.cycles += 1;
  const double n = static_cast<double>(metrics_.cycles);
  metrics_.bus_time_last = cycle_bus_time_;
  metrics_.bus_time_mean += (cycle_bus_time_ - metrics_.bus_time_mean) / n;
  metrics_.bus_time_max = std::max(metrics_.bus_time_max, cycle_bus_time_);
  metrics_.tx_bytes_last = static_cast<std::size_t>(tx);
  metrics_.rx_bytes_last = static_cast<std::size_t>(rx);
  metrics_.bytes_per_cycle_mean += (static_cast<double>(tx + rx) - metrics_.bytes_per_cycle_mean) / n;
}

DynamixelBackend::Tx DynamixelBackend::sync_write_words(std::uint8_t address,
                                                        const std::array<std::uint16_t, kJoints>& values) {
  std::array<std::uint8_t, kJoints> ids{};
  std::array<std::uint8_t, 2 * kJoints> data{};
  std::size_t n = 0;
  for (std::size_t k = 0; k < kJoints; ++k) {
    if (!servos_[k].present) continue;
    ids[n] = servos_[k].id;
    data[2 * n] = lo_byte(values[k]);
    data[2 * n + 1] = hi_byte(values[k]);
    ++n;
  }
  if (n == 0) return Tx::kOk;
  Packet p;
  build_sync_write(address, 2, ids.data(), data.data(), n, p);
  return send(p);
}

DynamixelBackend::Tx DynamixelBackend::sync_write_byte(std::uint8_t address, std::uint8_t value) {
  std::array<std::uint8_t, kJoints> ids{};
  std::array<std::uint8_t, kJoints> data{};
  std::size_t n = 0;
  for (const auto& s : servos_) {
    if (!s.present) continue;
    ids[n] = s.id;
    data[n] = value;
    ++n;
  }
  if (n == 0) return Tx::kOk;
  Packet p;
  build_sync_write(address, 1, ids.data(), data.data(), n, p);
  return send(p);
}

}  // namespace hexapod::dynamixel
