#include "hexapod/service/gateway.hpp"
#include "hexapod/service/realtime.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "hexapod/dds/context.hpp"
#include "hexapod/dds/rate_limited_log.hpp"
#include "hexapod/dds/ros_time.hpp"
#include "hexapod/dds/waiter.hpp"
#include "hexapod/hw/safety.hpp"
#include "hexapod/service/command_writers.hpp"
#include "hexapod/supervisor/gateway_core.hpp"
#include "hexapod/service/convert.hpp"
#include "hexapod/service/rejections.hpp"
#include "hexapod/service/latency.hpp"
#include "hexapod/service/rate_loop.hpp"

namespace hexapod::service {

namespace {

using Clock = std::chrono::steady_clock;
namespace profiles = dds::profiles;
namespace topics = dds::topics;
using supervisor::CommandMode;
using supervisor::GatewayCore;
using supervisor::GatewayPolicy;
using supervisor::HoldReason;

GatewayPolicy policy_of(const GatewayOptions& o, const RobotModel& m) {
  GatewayPolicy p;
  p.hold_limit = o.hold_limit > 0.0 ? o.hold_limit : m.safety.hold_limit;
  p.sit_speed = m.safety.sit_speed;
  p.sit_height = m.safety.sit_height;
  p.period = std::chrono::duration<double>(o.common.period()).count();
  p.safe_timeout = o.safe_timeout;
  p.safe_relax = o.safe_state == "relax";
  p.hold_at_start = o.at_start == "hold";
  p.follow_gait = o.at_start == "relax";
  p.speed_fraction = o.speed_fraction;
  return p;
}

}  // namespace

struct GatewayService::Impl {
  Impl(GatewayOptions opt, const RobotModel& m, std::unique_ptr<hw::HardwareInterface> h)
      : o(std::move(opt)), model(m), hw(std::move(h)), dds(context_options(o.common)),
        js_writer(dds.create_writer<sensor_msgs::msg::JointState>(topics::kJointStates, profiles::kSensorStream.writer)),
        imu_writer(dds.create_writer<sensor_msgs::msg::Imu>(topics::kImu, profiles::kSensorStream.writer)),
        diag_writer(dds.create_writer<diagnostic_msgs::msg::DiagnosticArray>(topics::kDiagnostics, profiles::kDiagnostics.writer)),
        status_writer(dds.create_writer<hexapod_msgs::msg::GatewayStatus>(topics::kGatewayStatus, profiles::kState.writer)),
        cmd_reader(dds.create_reader<hexapod_msgs::msg::JointCommand>(topics::kJointCommands, profiles::kCommandStream.reader,
                                                                     writer_callbacks())),
        core(m, *hw, policy_of(o, m)) {
    if (o.truth)
      truth_writer = std::make_unique<dds::Writer<hexapod_msgs::msg::SimTruth>>(
          dds.create_writer<hexapod_msgs::msg::SimTruth>(topics::kSimTruth, profiles::kSensorStream.writer));
    if (o.at_start == "relax")  // torque follows the gait: off while the control service's gait is relaxed
      gait_reader = std::make_unique<dds::Reader<hexapod_msgs::msg::GaitState>>(
          dds.create_reader<hexapod_msgs::msg::GaitState>(topics::kGaitState, profiles::kState.reader));
    waiter.attach(cmd_reader);
    init_joint_state(model, js);
    cmd.position().reserve(kJoints);
    cmd.name().reserve(kJoints);
  }

  int run();
  dds::ReaderCallbacks writer_callbacks();
  bool track_writers(double now_wall);
  void note_commander(const eprosima::fastdds::dds::SampleInfo& info);
  void take_commands(double now_wall);
  bool follow_gait();
  void publish_state(const hw::RobotState& s);
  void wait_for_answer(const hw::RobotState& state);
  void publish_diagnostics(const hw::RobotState& s);
  bool track_fault(const GatewayCore::Cycle& c);
  void track_sit(double wall);
  void go_safe_and_stop();

  GatewayOptions o;
  const RobotModel& model;
  std::unique_ptr<hw::HardwareInterface> hw;
  CommandWriters writers;  // before dds: the reader's listener feeds it
  eprosima::fastrtps::rtps::GUID_t commander;  // the writer of the last command followed; unknown: none yet
  dds::Context dds;
  dds::Writer<sensor_msgs::msg::JointState> js_writer;
  dds::Writer<sensor_msgs::msg::Imu> imu_writer;
  dds::Writer<diagnostic_msgs::msg::DiagnosticArray> diag_writer;
  dds::Writer<hexapod_msgs::msg::GatewayStatus> status_writer;  // the control service obeys this one
  hexapod_msgs::msg::GatewayStatus status;
  RejectionReport rejection_report;
  dds::Reader<hexapod_msgs::msg::JointCommand> cmd_reader;
  std::unique_ptr<dds::Writer<hexapod_msgs::msg::SimTruth>> truth_writer;
  std::unique_ptr<dds::Reader<hexapod_msgs::msg::GaitState>> gait_reader;  // at_start "relax" only
  hexapod_msgs::msg::GaitState gait;
  supervisor::GaitStateWatch gait_watch;
  hexapod_msgs::msg::SimTruth truth;
  dds::Waiter waiter;
  GatewayCore core;
  std::atomic<bool> stopping{false};

  sensor_msgs::msg::JointState js;
  sensor_msgs::msg::Imu imu;
  hexapod_msgs::msg::JointCommand cmd;
  diagnostic_msgs::msg::DiagnosticArray diag;
  std::vector<hw::DiagStatus> diag_items;
  LatencyTracker latency;
  RateLoop* loop = nullptr;

  std::uint64_t seq = 0;           // JointState samples written (= their DDS sequence numbers)
  std::uint64_t answered_seq = 0;  // state_seq of the newest valid command
  std::uint64_t lockstep_resends = 0;  // states sent again for want of an answer (lockstep)
  std::uint64_t commands = 0, invalid_commands = 0, hw_errors = 0;
  std::uint64_t last_command_seq = 0;  // JointCommand.seq of the newest one used
  std::int64_t last_command_ns = 0;     // when it was taken (CLOCK_MONOTONIC), for the event log
  std::uint64_t commands_superseded = 0, commands_lost = 0;
  std::uint64_t command_missed_in_run = 0;
  std::uint64_t state_offered_missed_in_run = 0;  // up to the last state written, not the stop
  // Counters at --stats-after (the summary's "window": steady state, start-up excluded).
  struct Counts {
    std::uint64_t lost = 0, superseded = 0, deadline_missed = 0, overruns = 0, state_deadline_offered = 0;
  };
  Counts counts() const;
  bool window_open = false;
  Counts window_start;
  std::string last_invalid;
  hw::HwResult last_read = hw::HwResult::kOk;
  hw::HwResult last_write = hw::HwResult::kOk;
  std::string fault_text;   // its ERROR diagnostics, e.g. "servo FR2_femur: overload"
  Clock::time_point t0 = Clock::now();
  std::chrono::system_clock::time_point sys0 = std::chrono::system_clock::now();
  double backend_time = 0.0;  // s since start: wall clock, or periods done in lockstep
  dds::RateLimitedLog invalid_log, hw_log, mode_log;
  const std::string diag_node = diagnostic_node(o.common.ros_namespace, "gateway");  // "r1/gateway" on /diagnostics
};

// One controller per robot (include/hexapod/service/command_writers.hpp): the joint-command
// reader's matches name the writers, every command taken says which one sent it.
dds::ReaderCallbacks GatewayService::Impl::writer_callbacks() {
  dds::ReaderCallbacks cb;
  cb.on_writer_matched = [this](const eprosima::fastrtps::rtps::GUID_t& guid, bool matched) {
    CommandWriters::Key key{};
    std::copy(guid.guidPrefix.value, guid.guidPrefix.value + 12, key.begin());
    std::copy(guid.entityId.value, guid.entityId.value + 4, key.begin() + 12);
    if (!matched) return writers.unmatched(key);
    std::ostringstream d;
    d << guid;
    const std::string participant = dds.participant_name(guid.guidPrefix);
    if (!participant.empty()) d << " (participant '" << participant << "')";
    writers.matched(key, d.str());
  };
  return cb;
}

// Who commanded: every change of the writer whose commands are followed is logged with its GUID,
// participant and certificate subject. Not while two writers conflict (the hold's error names
// them both); after it, once if the writer followed is another than before.
void GatewayService::Impl::note_commander(const eprosima::fastdds::dds::SampleInfo& info) {
  const eprosima::fastrtps::rtps::GUID_t& writer = info.sample_identity.writer_guid();
  if (writers.conflicted() || writer == commander) return;
  spdlog::info("gateway: joint commands {}from {}", commander == eprosima::fastrtps::rtps::GUID_t::unknown() ? "" : "now ",
               dds.describe_writer(writer));
  commander = writer;
}

// True when the hold for a second commanding writer began or ended.
bool GatewayService::Impl::track_writers(double now_wall) {
  if (!writers.update(now_wall)) return false;
  if (writers.conflicted())
    spdlog::error("gateway: {}: holding the last safe goal", writers.describe(now_wall));
  else
    spdlog::warn("gateway: one joint-command writer again: following joint commands");
  return true;
}

void GatewayService::Impl::take_commands(double now_wall) {
  eprosima::fastdds::dds::SampleInfo info;
  std::size_t taken = 0;
  auto each = [&](const eprosima::fastdds::dds::SampleInfo& i) {
    CommandWriters::Key key{};
    for (std::size_t b = 0; b < key.size(); ++b) key[b] = i.publication_handle.value[b];
    writers.commanded(key, now_wall);
  };
  if (!cmd_reader.take_latest(cmd, &info, &taken, each)) return;
  JointVector q{};
  const std::string why = decode_joint_command(cmd, model, q);
  if (!why.empty()) {
    ++invalid_commands;
    last_invalid = why;
    invalid_log.warn("joint command refused: " + why);
    return;
  }
  ++commands;
  note_commander(info);
  // Of the commands since the last one used: `taken - 1` arrived but a newer one came in the same
  // cycle (superseded); the rest of the seq gap never arrived (lost). A control restart resets seq.
  commands_superseded += taken - 1;
  if (last_command_seq != 0 && cmd.seq() > last_command_seq) {
    const std::uint64_t gap = cmd.seq() - last_command_seq;
    if (gap > taken) {
      commands_lost += gap - taken;
      if (o.common.event_log != nullptr)
        o.common.event_log->record("command_lost", cmd_reader.entity()->get_topicdescription()->get_name(), last_command_ns, dds::EventLog::now_ns(), gap - taken);
      spdlog::debug("gateway: {} joint commands lost before seq {}", gap - taken, cmd.seq());
    }
  }
  last_command_seq = cmd.seq();
  if (o.common.event_log != nullptr) last_command_ns = dds::EventLog::now_ns();
  command_missed_in_run = cmd_reader.status().deadline_missed;  // excludes the shutdown tail
  core.command(q, now_wall);
  answered_seq = cmd.state_seq();
  latency.answered(cmd.state_seq(), info.reception_timestamp.to_ns());
}

GatewayService::Impl::Counts GatewayService::Impl::counts() const {
  Counts c;
  c.lost = commands_lost;
  c.superseded = commands_superseded;
  c.deadline_missed = command_missed_in_run;
  c.overruns = loop != nullptr ? loop->stats().overruns : 0;
  c.state_deadline_offered = state_offered_missed_in_run;
  return c;
}

// at_start "relax": torque only while the control service's gait is out of RELAX (its GaitState
// says so); RELAX turns it off, whatever the mode, until a GaitState says otherwise.
// True when the hold for a new control service began or ended (diagnostics say so at once).
bool GatewayService::Impl::follow_gait() {
  if (!gait_reader) return false;
  const bool held_before = core.new_control_hold();
  eprosima::fastdds::dds::SampleInfo info;
  while (gait_reader->take_latest(gait, &info)) {
    const bool was_holding = core.new_control_hold();
    supervisor::GaitStateWatch::Writer writer{};
    for (std::size_t b = 0; b < writer.size(); ++b) writer[b] = info.publication_handle.value[b];
    gait_watch.see(core, writer, gait.phase() == hexapod_msgs::msg::GaitState_Constants::PHASE_RELAXED,
                   gait.last_command_id(), gait.last_command_accepted());
    if (core.new_control_hold() && !was_holding)
      spdlog::warn("gateway: a new control service reports RELAX while the robot stands: holding the last goal until it stands");
  }
  return core.new_control_hold() != held_before;
}

// Fault policy (docs/hardware.md): read() == kFault (a servo overheating or overloaded, the sim
// overturned) holds the last safe goal until the backend reports no fault. Holding keeps the
// feet where they are; relaxing would drop the chest, on a slope downhill. Returns true when
// the state changed, so that /diagnostics says so at once instead of within a second.
bool GatewayService::Impl::track_fault(const GatewayCore::Cycle& c) {
  if (!c.fault_changed) return false;
  if (core.faulted()) {
    diag_items.clear();
    hw->diagnostics(diag_items);
    fault_text.clear();
    for (const auto& d : diag_items)
      if (d.level == hw::DiagLevel::kError) fault_text += (fault_text.empty() ? "" : ", ") + d.name + ": " + d.message;
    if (fault_text.empty()) fault_text = std::string("backend ") + hw->name() + ": " + to_string(core.fault());
    spdlog::error("gateway: hardware fault ({}): holding the last safe goal", fault_text);
  } else {
    spdlog::warn("gateway: hardware fault cleared ({}): following joint commands again", fault_text);
  }
  return true;
}

// The planned sit (GatewayCore): which hold outlasted its bound, then seated, then acknowledged.
void GatewayService::Impl::track_sit(double wall) {
  if (!core.sitting()) {
    spdlog::warn("gateway: RELAX commanded: the planned sit ends, torque off (the robot stays where it sat)");
    return;
  }
  if (core.seated()) {
    spdlog::error("gateway: planned sit done after lowering {:.0f} mm{}: torque off; command RELAX to acknowledge",
                  1e3 * core.sit().lowered_by(), core.sit().stuck() ? " (as far as the legs could follow)" : "");
    return;
  }
  const double held = wall - core.held_since();
  spdlog::error("gateway: {} held for {:.1f} s, past the hold limit: sitting down ({:.0f} mm at {:.0f} mm/s, feet where they are), "
                "then torque off", supervisor::to_string(core.sit_cause()), held, 1e3 * core.sit().drop(), 1e3 * core.policy().sit_speed);
  if (o.common.event_log != nullptr) {
    const std::int64_t now_ns = dds::EventLog::now_ns();
    o.common.event_log->record("planned_sit", supervisor::to_string(core.sit_cause()),
                               now_ns - static_cast<std::int64_t>(held * 1e9), now_ns);
  }
}

// Lockstep: the simulation stands still until a command answers the state just sent. A state or
// its answer lost (both best effort) is sent again, never stepped past: stepping on with the old
// goal made a run depend on the host's load (seen under ctest -j2: a robot walking without its
// controller for seconds). The control answers a repeated stamp without ticking again.
void GatewayService::Impl::wait_for_answer(const hw::RobotState& state) {
  const auto resend = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.lockstep_resend));
  const auto warn = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.lockstep_timeout));
  const auto since = Clock::now();
  auto resend_at = since + resend, warn_at = since + warn;
  while (!stopping.load() && answered_seq < seq) {
    if (waiter.wait(std::chrono::milliseconds(20)) == dds::WaitResult::kData)
      take_commands(std::chrono::duration<double>(Clock::now() - t0).count());
    const auto now = Clock::now();
    if (answered_seq >= seq || stopping.load()) break;
    if (now >= resend_at) {
      publish_state(state);
      ++lockstep_resends;
      resend_at = now + resend;
    }
    if (now >= warn_at) {
      spdlog::warn("gateway: lockstep: no joint command has answered for {:.1f} s: the simulation waits for the control service",
                   std::chrono::duration<double>(now - since).count());
      warn_at = now + warn;
    }
  }
}

void GatewayService::Impl::publish_state(const hw::RobotState& s) {
  const auto stamp = dds::to_ros_time(sys0 + std::chrono::duration_cast<std::chrono::system_clock::duration>(
                                                  std::chrono::duration<double>(backend_time)));
  fill_joint_state(s, stamp, js);
  fill_imu(s.imu, stamp, imu);
  ++seq;
  latency.sent(seq, std::chrono::duration_cast<std::chrono::nanoseconds>(
                        std::chrono::system_clock::now().time_since_epoch()).count());
  // The IMU first: control ticks on the joint state and takes the IMU sample that went out just
  // before it, so a tick pairs the joints with the attitude of the same period (written the other
  // way round, a tick mostly saw the previous period's attitude, and runs varied with the race).
  imu_writer.write(imu);
  js_writer.write(js);
  if (truth_writer) {
    o.truth(truth);
    truth.header().stamp(stamp);
    truth_writer->write(truth);
  }
}

void GatewayService::Impl::publish_diagnostics(const hw::RobotState& s) {
  diag_items.clear();
  hw->diagnostics(diag_items);
  const CycleStats cs = loop != nullptr ? loop->stats() : CycleStats{};
  const auto& sc = core.safety().counters();
  const auto rs = cmd_reader.status();
  hw::DiagStatus g;
  g.name = "gateway";
  g.hardware_id = hw->name();
  const supervisor::GatewayHealth health = supervisor::gateway_health(
      core, fault_text, last_read, writers.conflicted(),
      writers.conflicted() ? writers.describe(std::chrono::duration<double>(Clock::now() - t0).count()) : std::string(),
      o.insecure_warning);
  g.level = health.level;
  g.message = health.message;
  status.header().stamp(dds::ros_now());
  status.level(static_cast<std::uint8_t>(health.level));
  status.fault(static_cast<std::uint8_t>(health.fault));
  status.message(health.message);
  status_writer.write(status);
  auto kv = [&](const char* k, const std::string& v) { g.values.emplace_back(k, v); };
  kv("cycles", std::to_string(cs.cycles));
  kv("overruns", std::to_string(cs.overruns));
  kv("cycle_work_mean_ms", std::to_string(cs.mean_ms));
  kv("cycle_work_p99_ms", std::to_string(cs.p99_ms));
  kv("commands", std::to_string(commands));
  kv("command_writers", std::to_string(writers.matched_count()));
  kv("commands_superseded", std::to_string(commands_superseded));
  kv("commands_lost", std::to_string(commands_lost));
  kv("invalid_commands", std::to_string(invalid_commands));
  kv("last_invalid_command", last_invalid);
  kv("command_deadline_missed", std::to_string(rs.deadline_missed));
  kv("latency_p50_us", std::to_string(latency.percentile_us(50)));
  kv("latency_p99_us", std::to_string(latency.percentile_us(99)));
  kv("safety_non_finite", std::to_string(sc.non_finite));
  kv("safety_clamped", std::to_string(sc.clamped));
  kv("safety_rate_limited", std::to_string(sc.rate_limited));
  kv("backend_errors", std::to_string(hw_errors));
  kv("state_seq", std::to_string(s.seq));
  rejection_report.add_to(g, dds.rejections(), Clock::now());
  diag_items.push_back(std::move(g));
  to_diagnostics(diag_items, diag_node, dds::ros_now(), diag);
  diag_writer.write(diag);
}

void GatewayService::Impl::go_safe_and_stop() {
  if (o.before_stop) o.before_stop();
  // Bring the robot to its safe pose before releasing it (at most 1 s); never commanded, or
  // relaxed (torque off): no motion. A planned sit goes on down instead (never up again), within
  // the same second.
  if (!o.lockstep && core.sitting() && !core.seated()) {
    RateLoop sit_loop(o.common.period());
    hw::RobotState s;
    const double T = std::chrono::duration<double>(o.common.period()).count();
    for (int k = 0; k < static_cast<int>(1.0 / T) && !core.seated(); ++k) {
      const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
      core.cycle(wall, wall, s);
      sit_loop.wait();
    }
  } else if (!o.lockstep && core.mode() != CommandMode::kWaiting && !core.relaxed() && !core.sitting()) {
    RateLoop safe_loop(o.common.period());
    hw::RobotState s;
    const double T = std::chrono::duration<double>(o.common.period()).count();
    for (int k = 0; k < static_cast<int>(1.0 / T); ++k) {
      backend_time = std::chrono::duration<double>(Clock::now() - t0).count();
      if (core.step_to_stand(backend_time, s)) break;
      safe_loop.wait();
    }
  }
  hw->stop();
}

int GatewayService::Impl::run() {
  const hw::HwResult started = hw->start();
  if (started != hw::HwResult::kOk) {
    diag_items.clear();
    hw->diagnostics(diag_items);
    spdlog::error("gateway: backend '{}' failed to start: {}", hw->name(), hw::to_string(started));
    for (const auto& d : diag_items) spdlog::error("  {}: {}", d.name, d.message);
    return kExitHardware;
  }
  const double T = std::chrono::duration<double>(o.common.period()).count();
  if (o.wait_subscribers > 0 && !imu_writer.wait_for_readers(o.wait_subscribers, std::chrono::seconds(20))) {
    spdlog::error("gateway: fewer than {} subscribers of the robot's state after 20 s", o.wait_subscribers);
    hw->stop();
    return kExitTimeout;
  }
  hw::RobotState state;
  last_read = core.start(state);
  if (core.torque_adopted())
    spdlog::warn("gateway: the servos already hold torque (a gateway before this one ended without relaxing them): "
                 "holding where the joints are; RELAX turns torque off");
  for (std::size_t k = 0; k < kJoints && o.at_start == "hold" && core.unknown_joints() > 0; ++k)
    if (!std::isfinite(state.position[k]))
      spdlog::warn("gateway: position of {} unknown at start: torque stays off until the first joint command",
                   model.joint(k).name);
  publish_state(state);
  RateLoop rate(o.common.period());
  loop = &rate;
  rate.set_event_log(o.common.event_log);
  spdlog::info("gateway: backend {} up, {} Hz{}, topics under /{}", hw->name(), 1.0 / T, o.lockstep ? " lockstep" : "",
               o.common.ros_namespace);
  double next_diag = 0.0;
  const bool timed = o.common.duration > 0.0;
  while (!stopping.load()) {
    if (o.lockstep) {
      wait_for_answer(state);
      backend_time += T;
    } else {
      rate.wait();
      backend_time = std::chrono::duration<double>(Clock::now() - t0).count();
    }
    if (stopping.load()) break;
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    take_commands(wall);
    if (track_writers(wall)) next_diag = wall;  // before the targets: a second writer's first command is not followed
    if (!window_open && o.common.stats_after > 0.0 && wall >= o.common.stats_after) {
      window_open = true;
      window_start = counts();
    }
    if (follow_gait()) next_diag = wall;
    core.second_writer(writers.conflicted());
    const CommandMode before = core.mode();
    const GatewayCore::Cycle c = core.cycle(wall, backend_time, state);
    if (c.mode_changed)
      spdlog::log(core.mode() == CommandMode::kActive ? spdlog::level::info : spdlog::level::warn,
                  "gateway: joint commands {} -> {} ({:.0f} ms since the last one)", to_string(before),
                  to_string(core.mode()), 1e3 * core.silence(wall));
    const hw::HwResult w = c.write;
    last_write = w;
    last_read = c.read;
    if (w != hw::HwResult::kOk || last_read != hw::HwResult::kOk) {
      ++hw_errors;
      hw_log.warn(std::string("gateway: backend ") + hw::to_string(w != hw::HwResult::kOk ? w : last_read));
      if (last_read == hw::HwResult::kClosed || w == hw::HwResult::kClosed) {
        spdlog::error("gateway: backend '{}' closed (port vanished?): stopping", hw->name());
        publish_diagnostics(state);
        hw->stop();
        return kExitHardware;
      }
    }
    if (track_fault(c)) next_diag = wall;
    if (c.sit_changed) {
      track_sit(wall);
      next_diag = wall;
    }
    state_offered_missed_in_run = js_writer.status().deadline_missed;  // misses before this state
    publish_state(state);
    if (wall >= next_diag) {
      publish_diagnostics(state);
      next_diag = wall + 1.0;
    }
    if (!o.lockstep) rate.work_done();  // lockstep cycles wait for commands, not the clock
    if (timed && (o.lockstep ? backend_time : wall) >= o.common.duration) break;
  }
  publish_diagnostics(state);
  go_safe_and_stop();
  const CycleStats cs = rate.stats();
  const auto rs = cmd_reader.status();
  nlohmann::json j = {{"cycles", seq}, {"overruns", cs.overruns}, {"work_p99_ms", cs.p99_ms}, {"work_max_ms", cs.max_ms},
                      {"wake_late_max_ms", cs.wake_late_max_ms}, {"wakes_late_over_period", cs.wakes_late_over_period},
                      {"commands", commands},
                      {"commands_superseded", commands_superseded}, {"commands_lost", commands_lost},
                      {"invalid_commands", invalid_commands},
                      {"command_deadline_missed", command_missed_in_run}, {"command_deadline_missed_total", rs.deadline_missed},
                      {"command_samples_lost", rs.samples_lost},
                      {"latency_count", latency.count()}, {"latency_p50_us", latency.percentile_us(50)},
                      {"latency_p99_us", latency.percentile_us(99)}, {"latency_max_us", latency.max_us()},
                      {"backend_errors", hw_errors}, {"lockstep", o.lockstep}, {"lockstep_resends", lockstep_resends}, {"period_ms", o.common.period_ms}};
  j["samples_rejected"] = rejections_json(dds.rejections());
  j["memory_locked_kib"] = locked_kib();  // 0 without --mlockall
  j["state_deadline_offered_missed"] = state_offered_missed_in_run;
  j["state_deadline_offered_missed_total"] = js_writer.status().deadline_missed;
  if (window_open) {
    const Counts end = counts();
    j["window"] = {{"from_s", o.common.stats_after}, {"commands_lost", end.lost - window_start.lost},
                   {"commands_superseded", end.superseded - window_start.superseded},
                   {"command_deadline_missed", end.deadline_missed - window_start.deadline_missed},
                   {"overruns", end.overruns - window_start.overruns},
                   {"state_deadline_offered_missed", end.state_deadline_offered - window_start.state_deadline_offered}};
  }
  write_summary(o.common, j.dump());
  spdlog::info("gateway: {} cycles, {} overruns, work p99 {:.2f} ms; {} commands ({} invalid); latency p50 {:.0f} us p99 {:.0f} us max {:.0f} us",
               cs.cycles, cs.overruns, cs.p99_ms, commands, invalid_commands, latency.percentile_us(50),
               latency.percentile_us(99), latency.max_us());
  return kExitOk;
}

GatewayService::GatewayService(GatewayOptions options, const RobotModel& model, std::unique_ptr<hw::HardwareInterface> hw)
    : impl_(std::make_unique<Impl>(std::move(options), model, std::move(hw))) {}
GatewayService::~GatewayService() = default;
int GatewayService::run() { return impl_->run(); }
void GatewayService::stop() {
  impl_->stopping.store(true);
  impl_->waiter.stop();
}

}  // namespace hexapod::service
