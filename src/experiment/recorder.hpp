// The runner's own DDS participant for one run: records stability, imu, sim_truth and gait_state
// into rows keyed by stamp, and sends the run's gait commands (stand, walk) to the control service.
// Callbacks run on Fast DDS's listener threads; everything they touch is behind one mutex.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "hexapod/dds/context.hpp"
#include "hexapod/core/posture.hpp"
#include "hexapod/experiment/record.hpp"

namespace hexapod::experiment {

class Recorder {
 public:
  // Throws dds::DdsError when the participant or an endpoint cannot be created.
  explicit Recorder(dds::ContextOptions options);
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // True once the control service's stability and gait_state writers and gait_command reader match.
  bool wait_for_control(std::chrono::milliseconds timeout);

  // Sends a GaitCommand (STAND, WALK ... of GaitCommand.idl) and waits for GaitState's verdict.
  // Returns "" when accepted, else why not (rejected with the service's reason, or no verdict).
  // lease_s: how long a WALK lasts without a renewal (GaitCommand.lease_duration, s of wall time).
  std::string command(std::uint8_t command, ControllerMode controller, const GaitDefaults& gait,
                      std::chrono::milliseconds timeout, double lease_s = 0.0);
  // RENEW of the last accepted WALK with the lease (s), not waited for: the walk's sender is
  // alive. False when there is no walk to renew or the write failed.
  bool renew(double lease_s);

  // Latest ground truth (for the run loop: progress and overturn).
  double sim_time() const { return sim_time_.load(); }
  bool overturned() const { return overturned_.load(); }
  std::uint64_t truth_samples() const { return truth_samples_.load(); }

  // Everything recorded so far, ordered by stamp; the newest GaitState cycle count and overturn cause.
  std::vector<Row> rows() const;
  std::uint32_t cycles() const;
  // The newest GaitState: fault flag and reason, and phase.
  bool gait_fault(std::string* reason = nullptr, std::uint8_t* phase = nullptr) const;
  std::string overturn_cause() const;

 private:
  void on_stability();
  void on_imu();
  void on_truth();
  void on_gait_state();
  Row& row(std::int64_t stamp_ns);  // caller holds mutex_

  struct Endpoints;
  std::unique_ptr<dds::Context> ctx_;
  std::unique_ptr<Endpoints> ep_;
  mutable std::mutex mutex_;
  std::condition_variable verdict_cv_;
  std::map<std::int64_t, Row> rows_;
  std::uint32_t cycles_ = 0;
  std::uint32_t verdict_id_ = 0;
  std::uint32_t walk_id_ = 0;  // the last accepted WALK's command id (0: none)
  bool verdict_accepted_ = false;
  std::string verdict_reason_;
  std::string overturn_cause_;
  bool fault_ = false;
  std::string fault_reason_;
  std::uint8_t phase_ = 0;
  std::atomic<double> sim_time_{0.0};
  std::atomic<bool> overturned_{false};
  std::atomic<std::uint64_t> truth_samples_{0};
  std::atomic<bool> ready_{false};  // endpoints assigned: callbacks may take samples
};

}  // namespace hexapod::experiment
