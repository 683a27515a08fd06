// A HardwareInterface that injects faults by call number around a real backend (loopback), as
// ros2_control's mock components do: read() or write() call N returns a chosen result for K
// calls. Every write's targets are kept, so a test can say what reached the servos.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include "hexapod/hw/hardware.hpp"

namespace hexapod::supervisor::test {

class FaultyHardware : public hw::HardwareInterface {
 public:
  explicit FaultyHardware(std::unique_ptr<hw::HardwareInterface> inner) : inner_(std::move(inner)) {}

  // Calls at..at+count-1 (0-based, counted from the first call) return r instead.
  void fail_read(std::size_t at, std::size_t count, hw::HwResult r) { read_fault_ = {at, count, r}; }
  void fail_write(std::size_t at, std::size_t count, hw::HwResult r) { write_fault_ = {at, count, r}; }
  std::size_t reads() const { return reads_; }  // read() calls so far

  hw::HwResult start() override { return inner_->start(); }
  hw::HwResult read(double now, hw::RobotState& out) override {
    const hw::HwResult r = inner_->read(now, out);
    return read_fault_.pick(reads_++, r);
  }
  hw::HwResult write(const hw::JointTargets& targets) override {
    writes.push_back(targets);
    const hw::HwResult r = write_fault_.pick(writes.size() - 1, hw::HwResult::kOk);
    // A write that fails does not reach the servos; one that succeeds goes to the real backend.
    if (r == hw::HwResult::kOk) return inner_->write(targets);
    return r;
  }
  bool torque_found_on() const override { return torque_found; }
  void stop() override { inner_->stop(); }
  void diagnostics(std::vector<hw::DiagStatus>& out) const override { inner_->diagnostics(out); }
  const char* name() const override { return "faulty"; }

  std::vector<hw::JointTargets> writes;  // every write() call's targets, in order
  bool torque_found = false;             // what torque_found_on() reports: servos left holding torque

 private:
  struct Fault {
    std::size_t at = 0, count = 0;
    hw::HwResult result = hw::HwResult::kOk;
    hw::HwResult pick(std::size_t call, hw::HwResult otherwise) const {
      return call >= at && call < at + count ? result : otherwise;
    }
  };
  std::unique_ptr<hw::HardwareInterface> inner_;
  Fault read_fault_, write_fault_;
  std::size_t reads_ = 0;
};

}  // namespace hexapod::supervisor::test
