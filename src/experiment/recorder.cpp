#include "recorder.hpp"

#include <cmath>
#include <random>
#include <thread>

#include "hexapod/core/units.hpp"
#include "hexapod/dds/ros_time.hpp"
#include "hexapod/core/kinematics.hpp"

namespace hexapod::experiment {
namespace {
namespace topics = dds::topics;
namespace profiles = dds::profiles;

std::int64_t stamp_ns(const std_msgs::msg::Header& h) { return dds::to_nanoseconds(h.stamp()).count(); }
}  // namespace

struct Recorder::Endpoints {
  dds::Reader<hexapod_msgs::msg::StabilityState> stability;
  dds::Reader<sensor_msgs::msg::Imu> imu;
  dds::Reader<hexapod_msgs::msg::SimTruth> truth;
  dds::Reader<hexapod_msgs::msg::GaitState> gait_state;
  dds::Writer<hexapod_msgs::msg::GaitCommand> gait_command;
};

Recorder::Recorder(dds::ContextOptions options) : ctx_(std::make_unique<dds::Context>(std::move(options))) {
  auto cb = [this](void (Recorder::*f)()) {
    dds::ReaderCallbacks c;
    c.on_data = [this, f] {
      if (ready_.load()) (this->*f)();
    };
    return c;
  };
  ep_ = std::make_unique<Endpoints>(Endpoints{
      ctx_->create_reader<hexapod_msgs::msg::StabilityState>(topics::kStability, profiles::kState.reader, cb(&Recorder::on_stability)),
      ctx_->create_reader<sensor_msgs::msg::Imu>(topics::kImu, profiles::kSensorStream.reader, cb(&Recorder::on_imu)),
      ctx_->create_reader<hexapod_msgs::msg::SimTruth>(topics::kSimTruth, profiles::kSensorStream.reader, cb(&Recorder::on_truth)),
      ctx_->create_reader<hexapod_msgs::msg::GaitState>(topics::kGaitState, profiles::kState.reader, cb(&Recorder::on_gait_state)),
      ctx_->create_writer<hexapod_msgs::msg::GaitCommand>(topics::kGaitCommand, profiles::kGaitCommand.writer)});
  ready_ = true;
  // Samples that arrived before the endpoints were assigned raised no callback we acted on.
  on_stability();
  on_imu();
  on_truth();
  on_gait_state();
}

// The context deletes its entities (and so stops the callbacks) before the members they use go.
Recorder::~Recorder() {
  ready_ = false;
  ctx_.reset();
}

Row& Recorder::row(std::int64_t stamp) {
  Row& r = rows_[stamp];
  r.stamp_ns = stamp;
  return r;
}

void Recorder::on_stability() {
  std::vector<dds::Sample<hexapod_msgs::msg::StabilityState>> samples;
  ep_->stability.take_all(samples);
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& s : samples) {
    const auto& m = s.data;
    Row& r = row(stamp_ns(m.header()));
    r.has_stability = true;
    r.margin_m = m.stability_margin();
    r.cog_proj_x = m.cog_projection().x();
    r.cog_proj_y = m.cog_projection().y();
    r.ideal_x = m.ideal_cog().x();
    r.ideal_y = m.ideal_cog().y();
    r.e_x = m.e_x();
    r.e_y = m.e_y();
    r.theta_c_x_deg = m.theta_c_x() * kRadToDeg;
    r.theta_c_y_deg = m.theta_c_y() * kRadToDeg;
    r.phase = m.phase();
    r.supporting_set = m.supporting_set();
    r.controller = m.controller();
    r.cycle = cycles_;
  }
}

void Recorder::on_imu() {
  std::vector<dds::Sample<sensor_msgs::msg::Imu>> samples;
  ep_->imu.take_all(samples);
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& s : samples) {
    Row& r = row(stamp_ns(s.data.header()));
    double x = kNaN, y = kNaN;
    const auto& o = s.data.orientation();
    roll_pitch_deg(o.w(), o.x(), o.y(), o.z(), x, y);
    r.has_imu = std::isfinite(x);
    r.imu_x_deg = x;
    r.imu_y_deg = y;
  }
}

void Recorder::on_truth() {
  std::vector<dds::Sample<hexapod_msgs::msg::SimTruth>> samples;
  ep_->truth.take_all(samples);
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& s : samples) {
    const auto& m = s.data;
    Row& r = row(stamp_ns(m.header()));
    r.has_truth = true;
    r.sim_time = m.sim_time();
    r.tilt_deg = m.tilt_deg();
    r.distance_m = m.distance_m();
    r.uphill_m = m.uphill_m();
    for (std::size_t i = 0; i < kLegs; ++i) r.contact[i] = m.foot_contact()[i];
    r.true_margin_m = m.true_margin_m();
    r.overturned = m.overturned();
    if (m.overturned() && overturn_cause_.empty()) overturn_cause_ = m.overturn_cause();
    sim_time_ = m.sim_time();
    if (m.overturned()) overturned_ = true;
    ++truth_samples_;
  }
}

void Recorder::on_gait_state() {
  std::vector<dds::Sample<hexapod_msgs::msg::GaitState>> samples;
  ep_->gait_state.take_all(samples);
  if (samples.empty()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& s : samples) {
      cycles_ = s.data.cycle_count();
      verdict_id_ = s.data.last_command_id();
      verdict_accepted_ = s.data.last_command_accepted();
      verdict_reason_ = s.data.reason();
      fault_ = s.data.fault();
      fault_reason_ = s.data.fault_reason();
      phase_ = s.data.phase();
    }
  }
  verdict_cv_.notify_all();
}

bool Recorder::wait_for_control(std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  auto left = [&] {
    return std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now());
  };
  return ep_->gait_command.wait_for_readers(1, timeout) && ep_->stability.wait_for_writers(1, left()) &&
         ep_->gait_state.wait_for_writers(1, left());
}

std::string Recorder::command(std::uint8_t command, ControllerMode controller, const GaitDefaults& gait,
                              std::chrono::milliseconds timeout, double lease_s) {
  hexapod_msgs::msg::GaitCommand msg;
  msg.header().stamp(dds::ros_now());
  msg.command(command);
  msg.step_length(gait.step_length);
  msg.step_height(gait.step_height);
  msg.period(gait.period);
  msg.controller(static_cast<std::uint8_t>(controller));
  msg.lease_duration(lease_s);
  msg.command_id(std::random_device{}() | 1u);  // non-zero, unlikely to repeat
  if (!ep_->gait_command.write(msg)) return "the gait command could not be written";
  std::unique_lock<std::mutex> lock(mutex_);
  if (!verdict_cv_.wait_for(lock, timeout, [&] { return verdict_id_ == msg.command_id(); }))
    return "no verdict from the control service within " + std::to_string(timeout.count()) + " ms";
  if (!verdict_accepted_) return "rejected: " + verdict_reason_;
  if (command == hexapod_msgs::msg::GaitCommand_Constants::WALK) walk_id_ = msg.command_id();
  return {};
}

bool Recorder::renew(double lease_s) {
  hexapod_msgs::msg::GaitCommand msg;  // the control reads a renewal's id and lease only
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (walk_id_ == 0) return false;
    msg.command_id(walk_id_);
  }
  msg.header().stamp(dds::ros_now());
  msg.command(hexapod_msgs::msg::GaitCommand_Constants::RENEW);
  msg.lease_duration(lease_s);
  return ep_->gait_command.write(msg);
}

std::vector<Row> Recorder::rows() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<Row> out;
  out.reserve(rows_.size());
  for (const auto& [stamp, r] : rows_) out.push_back(r);
  return out;
}

std::uint32_t Recorder::cycles() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return cycles_;
}

bool Recorder::gait_fault(std::string* reason, std::uint8_t* phase) const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (reason != nullptr) *reason = fault_reason_;
  if (phase != nullptr) *phase = phase_;
  return fault_;
}

std::string Recorder::overturn_cause() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return overturn_cause_;
}

}  // namespace hexapod::experiment
