#include "hexapod/service/control.hpp"
#include "hexapod/service/realtime.hpp"

#include <chrono>
#include <cmath>
#include <map>
#include <mutex>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "hexapod/core/control_core.hpp"
#include "hexapod/dds/context.hpp"
#include "hexapod/dds/rate_limited_log.hpp"
#include "hexapod/dds/ros_time.hpp"
#include "hexapod/dds/waiter.hpp"
#include "hexapod/supervisor/control_supervisor.hpp"
#include "hexapod/service/convert.hpp"
#include "hexapod/service/rate_loop.hpp"
#include "hexapod/service/rejections.hpp"

namespace hexapod::service {
namespace {

using Clock = std::chrono::steady_clock;
namespace profiles = dds::profiles;
namespace topics = dds::topics;
using supervisor::ControlSupervisor;
using supervisor::SensorFault;
using supervisor::SensorStream;

supervisor::SupervisorOptions supervisor_options(const ControlOptions& o) {
  return {std::chrono::duration<double>(o.common.period()).count(), o.lockstep, o.lockstep_timeout};
}

}  // namespace

struct ControlService::Impl {
  Impl(ControlOptions opt, const RobotModel& m, const GainSchedule* fuzzy)
      : o(std::move(opt)), model(m), sup(model, o.controller, fuzzy, o.posture, supervisor_options(o)), dds(context_options(o.common)),
        js_reader(dds.create_reader<sensor_msgs::msg::JointState>(topics::kJointStates, profiles::kSensorStream.reader,
                                                                  {{}, {}, [this] { on_joint_state(); }, {}})),
        imu_reader(dds.create_reader<sensor_msgs::msg::Imu>(topics::kImu, profiles::kSensorStream.reader,
                                                            {{}, {}, [this] { on_imu(); }, {}})),
        gait_reader(dds.create_reader<hexapod_msgs::msg::GaitCommand>(topics::kGaitCommand, profiles::kGaitCommand.reader)),
        status_reader(dds.create_reader<hexapod_msgs::msg::GatewayStatus>(topics::kGatewayStatus, profiles::kState.reader)),
        twist_reader(dds.create_reader<geometry_msgs::msg::Twist>(topics::kCmdVel, profiles::kCmdVelReader)),
        cmd_writer(dds.create_writer<hexapod_msgs::msg::JointCommand>(topics::kJointCommands, profiles::kCommandStream.writer)),
        stability_writer(dds.create_writer<hexapod_msgs::msg::StabilityState>(topics::kStability, profiles::kStability.writer)),
        gait_writer(dds.create_writer<hexapod_msgs::msg::GaitState>(topics::kGaitState, profiles::kState.writer)),
        diag_writer(dds.create_writer<diagnostic_msgs::msg::DiagnosticArray>(topics::kDiagnostics, profiles::kDiagnostics.writer)) {
    // Gait commands do not wake the loop: run() takes them once per period, so a command storm
    // costs a bounded batch per period (the reader holds at most 256) and no wake-ups; the waiter
    // only paces run() and wakes it on stop().
    cmd.position().assign(kJoints, 0.0);
    js.name().reserve(kJoints);
    js.position().reserve(kJoints);
    js.velocity().reserve(kJoints);
    js.effort().reserve(kJoints);
    stability.support_polygon().points().reserve(kLegs);
    period = std::chrono::duration<double>(o.common.period()).count();
  }

  // Joint states drive the tick from Fast DDS's receive thread: one thread wake-up less per
  // cycle than a WaitSet (the loop latency). Everything else runs in run()'s thread;
  // `mutex` keeps the two apart; ticks happen only while run() runs (not during construction).
  ~Impl() {
    std::lock_guard<std::mutex> lock(mutex);
    ticking = false;
  }
  void on_joint_state();
  void on_imu();
  int run();
  void handle_gait_commands(double now);
  void handle_cmd_vel(double now);
  void handle_joint_state(double now);
  void note_writer(SensorStream stream, const eprosima::fastdds::dds::SampleInfo& info, double now);
  void watch_gateway();
  void publish_gait_state();
  void publish_diagnostics();

  std::mutex mutex;     // declared before dds: outlives the receive threads
  bool ticking = false;  // guarded by mutex
  ControlOptions o;
  const RobotModel& model;
  ControlSupervisor sup;  // the policy: everything below is DDS wiring and counters
  dds::Context dds;
  dds::Reader<sensor_msgs::msg::JointState> js_reader;
  dds::Reader<sensor_msgs::msg::Imu> imu_reader;
  dds::Reader<hexapod_msgs::msg::GaitCommand> gait_reader;
  dds::Reader<hexapod_msgs::msg::GatewayStatus> status_reader;  // this robot's gateway: the fault contract
  dds::Reader<geometry_msgs::msg::Twist> twist_reader;
  dds::Writer<hexapod_msgs::msg::JointCommand> cmd_writer;
  dds::Writer<hexapod_msgs::msg::StabilityState> stability_writer;
  dds::Writer<hexapod_msgs::msg::GaitState> gait_writer;
  dds::Writer<diagnostic_msgs::msg::DiagnosticArray> diag_writer;  // people's view: the gateway reads no control status
  dds::Waiter waiter;
  std::atomic<bool> stopping{false};

  sensor_msgs::msg::JointState js;
  sensor_msgs::msg::Imu imu;
  hexapod_msgs::msg::JointCommand cmd;
  hexapod_msgs::msg::StabilityState stability;
  hexapod_msgs::msg::GaitState gait;
  std::vector<dds::Sample<hexapod_msgs::msg::GaitCommand>> gait_commands;
  geometry_msgs::msg::Twist twist;
  std::uint64_t twists_received = 0, twists_rejected = 0;
  Stability s;
  JointVector q{}, goal{};

  double period = 0.02;
  Clock::time_point t0 = Clock::now();
  double last_gait_state = -1.0;
  std::int64_t imu_sample_ns = -1;  // stamp of the newest IMU sample, valid or not
  bool js_pending = false;          // a joint state taken, not yet answered (lockstep: its IMU sample to come)
  std::uint64_t js_seq = 0;         // its DDS sequence number, which the command answers
  double gamma = 0.0, beta = 0.0;
  std::vector<dds::Sample<hexapod_msgs::msg::GatewayStatus>> statuses;
  const std::string diag_node = diagnostic_node(o.common.ros_namespace, "control");
  diagnostic_msgs::msg::DiagnosticArray diag_out;
  std::vector<hw::DiagStatus> diag_items;
  RejectionReport rejection_report;
  std::uint64_t invalid_states = 0, seq = 0;
  std::uint64_t tick_overruns = 0;  // ticks whose work took longer than the period
  Clock::time_point last_tick_start{};
  std::uint64_t js_missed_in_run = 0, imu_missed_in_run = 0, cmd_offered_missed_in_run = 0;
  bool window_open = false;  // --stats-after: counters at its start
  std::uint64_t window_js = 0, window_imu = 0, window_cmd_offered = 0, window_ticks = 0;
  std::uint64_t stability_published = 0;
  std::uint64_t commands_received = 0, commands_accepted = 0;
  std::map<std::string, std::uint64_t> rejected_by_kind;  // by Refusal: a bounded set whatever the commands carry
  dds::RateLimitedLog invalid_log, rejected_log;
};

void ControlService::Impl::publish_gait_state() {
  const supervisor::GaitReport r = sup.report();
  gait.header().stamp(dds::ros_now());
  gait.phase(static_cast<std::uint8_t>(r.phase));
  gait.cycle_count(r.cycles);
  gait.gait(static_cast<std::uint8_t>(r.gait));
  gait.controller(static_cast<std::uint8_t>(r.controller));
  gait.last_command_id(r.last_command_id);
  gait.last_command_accepted(r.last_accepted);
  gait.reason(r.reason);
  gait.fault(r.fault != nullptr);
  gait.fault_reason(r.fault != nullptr ? r.fault : "");
  gait_writer.write(gait);
}

// Verdicts at most one GaitState per loop period (ControlSupervisor::verdict_due); every command
// is counted.
void ControlService::Impl::handle_gait_commands(double now) {
  gait_commands.clear();
  gait_reader.take_all(gait_commands);
  for (const auto& c : gait_commands) {
    GaitRequest req;
    Refusal kind = Refusal::kNone;
    const std::string decode_error = decode_gait_command(c.data, req, &kind);
    const std::string why = sup.command(now, c.data.command_id(), req, decode_error, kind);
    ++commands_received;
    if (why.empty()) {
      ++commands_accepted;
      if (!req.renew)  // renewals are not logged: 4 a second from a walking hexapod_cmd
        spdlog::info("control: command {} ({}) accepted from {}", c.data.command_id(), to_string(req.type),
                     dds.describe_writer(c.info.sample_identity.writer_guid()));
    } else {
      ++rejected_by_kind[to_string(kind)];
      rejected_log.warn("control: command " + std::to_string(c.data.command_id()) + " rejected: " + why);  // a storm must not flood the log
    }
  }
  if (sup.verdict_due(now)) publish_gait_state();
}

// cmd_vel (geometry_msgs/Twist, as teleop_twist_keyboard, a joystick node or Nav2 send it): the
// supervisor walks at it on a short lease (a silent sender stops the robot at the next safe
// phase); refusals are counted and logged, not answered.
void ControlService::Impl::handle_cmd_vel(double now) {
  eprosima::fastdds::dds::SampleInfo info;
  if (!twist_reader.take_latest(twist, &info)) return;
  ++twists_received;
  const auto& l = twist.linear();
  const auto& a = twist.angular();
  Refusal kind = Refusal::kNone;
  const bool finite = std::isfinite(l.z()) && std::isfinite(a.x()) && std::isfinite(a.y());
  bool lease_started = false;
  const std::string why = sup.cmd_vel(now, l.x(), l.y(), a.z(), finite, kind, &lease_started);
  if (lease_started)  // renewals are not logged: 10-50 Hz from a teleop
    spdlog::info("control: cmd_vel walk lease started from {}", dds.describe_writer(info.sample_identity.writer_guid()));
  if (!why.empty()) {
    ++twists_rejected;
    rejected_log.warn("control: cmd_vel rejected: " + why);
  }
}

// One gateway per robot (supervisor/sensor_writers.hpp): every sample's writer goes to the
// policy, named (GUID, participant, certificate subject) the first time it is seen.
void ControlService::Impl::note_writer(SensorStream stream, const eprosima::fastdds::dds::SampleInfo& info, double now) {
  supervisor::SensorWriters::Key key{};
  for (std::size_t b = 0; b < key.size(); ++b) key[b] = info.publication_handle.value[b];
  if (sup.sensor_writer(stream, key, now)) sup.name_writer(stream, key, dds.describe_writer(info.sample_identity.writer_guid()));
}

void ControlService::Impl::handle_joint_state(double now) {
  eprosima::fastdds::dds::SampleInfo info;
  auto imu_writer = [&](const eprosima::fastdds::dds::SampleInfo& i) { note_writer(SensorStream::kImu, i, now); };
  auto js_writer = [&](const eprosima::fastdds::dds::SampleInfo& i) { note_writer(SensorStream::kJointStates, i, now); };
  if (imu_reader.take_latest(imu, nullptr, nullptr, imu_writer)) {
    imu_sample_ns = dds::to_nanoseconds(imu.header().stamp()).count();
    if (decode_imu(imu, gamma, beta).empty()) {
      sup.imu(now, 1e-9 * static_cast<double>(imu_sample_ns), gamma, beta);
    }
    imu_missed_in_run = imu_reader.status().deadline_missed;
  }
  if (js_reader.take_latest(js, &info, nullptr, js_writer)) {
    js_pending = true;
    js_seq = dds::sequence_number(info);
  }
  if (!js_pending) return;
  // Lockstep: a tick pairs the joints with the attitude of the same period, whichever topic's
  // sample arrived first; one lost is sent again by the gateway, which waits for the answer.
  if (o.lockstep && imu_sample_ns != dds::to_nanoseconds(js.header().stamp()).count()) return;
  js_pending = false;
  const std::string why = decode_joint_state(js, model, q);
  if (!why.empty()) {
    ++invalid_states;
    invalid_log.warn("control: joint state refused: " + why);
    return;
  }
  const std::int64_t stamp_ns = dds::to_nanoseconds(js.header().stamp()).count();
  if (!window_open && o.common.stats_after > 0.0 && now >= o.common.stats_after) {
    window_open = true;
    window_js = js_missed_in_run;
    window_imu = imu_missed_in_run;
    window_cmd_offered = cmd_offered_missed_in_run;
    window_ticks = sup.ticks();
  }
  js_missed_in_run = js_reader.status().deadline_missed;  // misses followed by data: not the shutdown tail
  cmd_offered_missed_in_run = cmd_writer.status().deadline_missed;
  // A repeated stamp (a lockstep resend) gets the same answer, no second tick.
  const bool ticked = sup.joint_state(now, stamp_ns, q, goal, s) == ControlSupervisor::Answer::kTicked;
  if (ticked)
    for (std::size_t k = 0; k < kJoints; ++k) cmd.position()[k] = goal[k];
  cmd.header().stamp(dds::ros_now());
  cmd.state_stamp(js.header().stamp());
  cmd.state_seq(js_seq);
  cmd.seq(++seq);
  cmd_writer.write(cmd);
  if (!ticked) return;
  fill_stability(s, js.header().stamp(), stability);
  if (stability_writer.write(stability)) ++stability_published;
  if (sup.changed()) publish_gait_state();
}

// Fault policy (docs/hardware.md, ControlSupervisor): this robot's gateway status with a fault (a
// servo overheating or overloaded, the backend closed, a second joint-command writer) stops the
// gait in its fault hold, as missing sensor data does. The topic is the robot's own (its
// namespace), typed: no /diagnostics text is parsed.
void ControlService::Impl::watch_gateway() {
  statuses.clear();
  status_reader.take_all(statuses);  // each one: a fault that began and ended between two looks still counts
  for (const auto& st : statuses)
    if (sup.gateway_status(st.data.fault() != hexapod_msgs::msg::GatewayStatus_Constants::FAULT_NONE, st.data.message()))
      publish_gait_state();
}

// The control's own status for people and ROS tools (the gateway's is the one the control obeys).
void ControlService::Impl::publish_diagnostics() {
  hw::DiagStatus st;
  st.name = "control";
  st.hardware_id = "control";
  st.message = std::string("gait: ") + to_string(sup.core().gait().phase());
  if (sup.writers_fault()) {  // ERROR: this robot's control is fed by two gateways
    st.level = hw::DiagLevel::kError;
    st.message = sup.writers_reason() + ", holding the stance; " + st.message;
  }
  st.values.emplace_back("ticks", std::to_string(sup.ticks()));
  st.values.emplace_back("invalid_joint_states", std::to_string(invalid_states));
  st.values.emplace_back("cmd_vel_rejected", std::to_string(twists_rejected));
  rejection_report.add_to(st, dds.rejections(), Clock::now());
  diag_items.assign(1, std::move(st));
  to_diagnostics(diag_items, diag_node, dds::ros_now(), diag_out);
  diag_writer.write(diag_out);
}

void ControlService::Impl::on_imu() {
  if (!o.lockstep) return;  // otherwise the joint state's tick takes the newest IMU sample
  std::lock_guard<std::mutex> lock(mutex);
  if (!ticking) return;
  handle_joint_state(std::chrono::duration<double>(Clock::now() - t0).count());
}

void ControlService::Impl::on_joint_state() {
  std::lock_guard<std::mutex> lock(mutex);
  if (!ticking) return;
  const auto start = Clock::now();
  handle_joint_state(std::chrono::duration<double>(start - t0).count());
  const auto end = Clock::now();
  auto ns = [](Clock::time_point t) { return std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count(); };
  if (end - start > o.common.period()) {  // the answer left later than the next state is due
    ++tick_overruns;
    if (o.common.event_log != nullptr) o.common.event_log->record("overrun", "tick", ns(start), ns(end));
  }
  // Where a delay sits in the chain: joint states reaching this process over 2 periods apart.
  if (o.common.event_log != nullptr && last_tick_start != Clock::time_point{} && start - last_tick_start > 2 * o.common.period())
    o.common.event_log->record("input_gap", "joint_states", ns(last_tick_start), ns(start));
  last_tick_start = start;
}

int ControlService::Impl::run() {
  spdlog::info("control: controller {}, posture law {}, topics under /{}", to_string(sup.core().posture().mode()),
               to_string(sup.core().posture().law()), o.common.ros_namespace);
  {
    std::lock_guard<std::mutex> lock(mutex);
    publish_gait_state();
    ticking = true;
  }
  const auto wait = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(period));
  while (!stopping.load()) {
    if (waiter.wait(wait) == dds::WaitResult::kStopped) break;
    std::lock_guard<std::mutex> lock(mutex);
    const double now = std::chrono::duration<double>(Clock::now() - t0).count();
    watch_gateway();
    handle_gait_commands(now);
    handle_cmd_vel(now);
    if (sup.watch_sensors(now)) publish_gait_state();
    if (sup.watch_writers(now)) {  // said at once, not within a second
      publish_gait_state();
      publish_diagnostics();
    }
    if (now - last_gait_state >= 1.0) {
      publish_gait_state();
      publish_diagnostics();
      last_gait_state = now;
    }
    if (o.common.duration > 0.0 && now >= o.common.duration) break;
  }
  std::lock_guard<std::mutex> lock(mutex);
  ticking = false;  // no tick after the last GaitState
  publish_gait_state();
  // Recorders get the last samples before the writers go (bounded: a dead reader does not hold us).
  stability_writer.entity()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(0, 500'000'000));
  std::uint64_t rejected = 0;
  for (const auto& [kind, n] : rejected_by_kind) rejected += n;
  // Deadline misses up to the last sample received: the misses after a peer's shutdown are not
  // misses of the run. The totals include them.
  nlohmann::json j = {{"ticks", sup.ticks()}, {"tick_overruns", tick_overruns}, {"invalid_joint_states", invalid_states}, {"repeated_states", sup.repeated_states()}, {"ik_failures", sup.core().ik_failures()},
                            {"joint_state_deadline_missed", js_missed_in_run}, {"imu_deadline_missed", imu_missed_in_run},
                            {"joint_state_deadline_missed_total", js_reader.status().deadline_missed},
                            {"joint_state_samples_lost", js_reader.status().samples_lost}, {"cycles", sup.core().gait().cycles()},
                            {"command_deadline_offered_missed", cmd_offered_missed_in_run},
                            {"command_deadline_offered_missed_total", cmd_writer.status().deadline_missed},
                            {"stability_published", stability_published}, {"walk_leases_expired", sup.leases_expired()},
                            {"cmd_vel_received", twists_received}, {"cmd_vel_rejected", twists_rejected},
                            {"gait_commands", {{"received", commands_received}, {"accepted", commands_accepted},
                                               {"rejected", rejected}, {"rejected_by_kind", rejected_by_kind}}},
                            {"samples_rejected", rejections_json(dds.rejections())},
                            {"memory_locked_kib", locked_kib()}};  // 0 without --mlockall
  if (window_open)
    j["window"] = {{"from_s", o.common.stats_after}, {"ticks", sup.ticks() - window_ticks},
                   {"joint_state_deadline_missed", js_missed_in_run - window_js}, {"imu_deadline_missed", imu_missed_in_run - window_imu},
                   {"command_deadline_offered_missed", cmd_offered_missed_in_run - window_cmd_offered}};
  write_summary(o.common, j.dump());
  spdlog::info("control: {} ticks, {} invalid joint states, {} IK failures", sup.ticks(), invalid_states, sup.core().ik_failures());
  return kExitOk;
}

ControlService::ControlService(ControlOptions options, const RobotModel& model, const GainSchedule* fuzzy)
    : impl_(std::make_unique<Impl>(std::move(options), model, fuzzy)) {}
ControlService::~ControlService() = default;
int ControlService::run() { return impl_->run(); }
void ControlService::stop() {
  impl_->stopping.store(true);
  impl_->waiter.stop();
}

}  // namespace hexapod::service
