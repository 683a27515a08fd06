// hexapod_monitor: a live view of every topic of one robot; --json, --record, --teleop.
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <random>

#include <spdlog/spdlog.h>

#include "hexapod/core/gait.hpp"
#include "hexapod/dds/context.hpp"
#include "hexapod/dds/ros_time.hpp"
#include "hexapod/dds/waiter.hpp"
#include "hexapod/core/model.hpp"
#include "hexapod/service/monitor.hpp"
#include "hexapod/service/options.hpp"
#include "hexapod/service/rejections.hpp"
#include "hexapod/dds/signal_watcher.hpp"

namespace {

using hexapod::service::kExitConfig;
using hexapod::service::kExitOk;
using hexapod::service::kExitTimeout;
using hexapod::service::kExitUsage;

// --teleop: a walk lasts 1 s unless renewed, and is renewed every 0.3 s while walking.
constexpr double kTeleopLease = 1.0;
constexpr auto kTeleopRenewal = std::chrono::milliseconds(300);

// Raw keyboard for --teleop; restores the terminal on destruction.
class RawTerminal {
 public:
  RawTerminal() {
    if (tcgetattr(STDIN_FILENO, &saved_) != 0) return;
    termios raw = saved_;
    raw.c_lflag &= static_cast<tcflag_t>(~(ICANON | ECHO));
    raw.c_cc[VMIN] = 0;
    raw.c_cc[VTIME] = 0;
    ok_ = tcsetattr(STDIN_FILENO, TCSANOW, &raw) == 0;
  }
  ~RawTerminal() {
    if (ok_) tcsetattr(STDIN_FILENO, TCSANOW, &saved_);
  }
  bool ok() const { return ok_; }
  int key() const {
    pollfd p{STDIN_FILENO, POLLIN, 0};
    char c = 0;
    if (poll(&p, 1, 0) > 0 && ::read(STDIN_FILENO, &c, 1) == 1) return c;
    return -1;
  }

 private:
  termios saved_{};
  bool ok_ = false;
};

void record_header(std::FILE* f) {
  std::fprintf(f, "stamp_s,margin_m,cog_x_m,cog_y_m,cog_z_m,proj_x_m,proj_y_m,ideal_x_m,ideal_y_m,e_x_m,e_y_m,"
                  "theta_c_x_rad,theta_c_y_rad,phase,supporting_set,controller,statically_stable,seq\n");
}

// seq: the writer's sequence number of the sample, contiguous for one control service, so a gap
// in the file is a lost sample.
void record(std::FILE* f, const hexapod_msgs::msg::StabilityState& s, std::uint64_t seq) {
  namespace dds = hexapod::dds;
  std::fprintf(f, "%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%u,%u,%u,%d,%llu\n",
               1e-9 * static_cast<double>(dds::to_nanoseconds(s.header().stamp()).count()), s.stability_margin(),
               s.cog().x(), s.cog().y(), s.cog().z(), s.cog_projection().x(), s.cog_projection().y(), s.ideal_cog().x(),
               s.ideal_cog().y(), s.e_x(), s.e_y(), s.theta_c_x(), s.theta_c_y(), s.phase(), s.supporting_set(),
               s.controller(), s.statically_stable() ? 1 : 0, static_cast<unsigned long long>(seq));
  // One write(2) per line (the line fits the stdio buffer): a killed monitor leaves every sample
  // up to the last complete line, and no torn line.
  std::fflush(f);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace hexapod::service;
  namespace dds = hexapod::dds;
  CLI::App app{"hexapod_monitor: live view of a robot's topics (rates, deadline misses, stability margin, gait\n"
               "phase, attitude, faults). Keys with --teleop: w walk, e/x forward/back, a/d turn, z/c sideways\n"
               "(by velocity), g next gait (tripod, ripple, wave), s stop, t stand, r relax,\n"
               "0 none / 1 linear-small / 2 linear-large / 3 fuzzy (next walk), q quit."};
  CommonOptions common;
  common.identity = "monitor";  // subscribes only; --teleop needs --identity operator
  bool json = false, teleop = false;
  std::string record_file;
  std::uint64_t samples = 0;
  double refresh = 0.5;
  add_common_options(app, common);
  app.add_flag("--json", json, "Print one JSON object per refresh instead of the view");
  app.add_option("--record", record_file, "Write every StabilityState sample to this CSV file");
  app.add_option("--samples", samples, "Stop after N stability samples (exit 4 if --duration ends first)");
  app.add_option("--refresh", refresh, "Seconds between views / JSON lines")->capture_default_str()->check(CLI::Range(0.05, 60.0));
  app.add_flag("--teleop", teleop, "Send gait commands from the keyboard");
  if (const int rc = parse(app, argc, argv); rc >= 0) return rc;
  try {
    finish_common_options(common);
  } catch (const CLI::Error& e) {
    std::fprintf(stderr, "hexapod_monitor: %s\n", e.what());
    return kExitUsage;
  }
  std::FILE* rec = nullptr;
  if (!record_file.empty()) {
    rec = std::fopen(record_file.c_str(), "w");
    if (rec == nullptr) {
      std::fprintf(stderr, "hexapod_monitor: cannot write %s\n", record_file.c_str());
      return kExitConfig;
    }
    record_header(rec);
  }
  try {
    const dds::ContextOptions o = context_options(common);
    dds::Waiter* waiting = nullptr;
    std::atomic<bool> stop_early{false};
    dds::SignalWatcher signals([&](int) {  // before the Context: its threads inherit the blocked signals
      stop_early = true;
      if (waiting != nullptr) waiting->stop();
    });
    dds::Context ctx(o);
    namespace t = dds::topics;
    namespace p = dds::profiles;
    auto js = ctx.create_reader<sensor_msgs::msg::JointState>(t::kJointStates, p::kSensorStream.reader);
    auto imu = ctx.create_reader<sensor_msgs::msg::Imu>(t::kImu, p::kSensorStream.reader);
    auto cmd = ctx.create_reader<hexapod_msgs::msg::JointCommand>(t::kJointCommands, p::kCommandStream.reader);
    // Recording: a KEEP_ALL reader, so no sample is overwritten before it is written out.
    auto stab = ctx.create_reader<hexapod_msgs::msg::StabilityState>(t::kStability, rec != nullptr ? p::kStability.reader : p::kState.reader);
    auto gait = ctx.create_reader<hexapod_msgs::msg::GaitState>(t::kGaitState, p::kState.reader);
    auto diag = ctx.create_reader<diagnostic_msgs::msg::DiagnosticArray>(t::kDiagnostics, p::kDiagnostics.reader);
    std::unique_ptr<dds::Writer<hexapod_msgs::msg::GaitCommand>> teleop_writer;
    if (teleop)
      teleop_writer = std::make_unique<dds::Writer<hexapod_msgs::msg::GaitCommand>>(
          ctx.create_writer<hexapod_msgs::msg::GaitCommand>(t::kGaitCommand, p::kGaitCommand.writer));
    dds::Waiter waiter;
    for (auto* e : {js.entity(), imu.entity(), cmd.entity(), stab.entity(), gait.entity(), diag.entity()}) waiter.attach(e);
    waiting = &waiter;
    if (stop_early) waiter.stop();
    std::unique_ptr<RawTerminal> term;
    hexapod::GaitDefaults walk;  // walk parameters sent by --teleop: the robot description's
    if (teleop) {
      walk = hexapod::load_robot_model(common.robot_file).gait;
      term = std::make_unique<RawTerminal>();
    }

    MonitorState st;
    st.ns = common.ros_namespace;
    st.domain = ctx.domain_id();
    std::vector<dds::Sample<sensor_msgs::msg::JointState>> js_s;
    std::vector<dds::Sample<sensor_msgs::msg::Imu>> imu_s;
    std::vector<dds::Sample<hexapod_msgs::msg::JointCommand>> cmd_s;
    std::vector<dds::Sample<hexapod_msgs::msg::StabilityState>> stab_s;
    std::vector<dds::Sample<hexapod_msgs::msg::GaitState>> gait_s;
    std::vector<dds::Sample<diagnostic_msgs::msg::DiagnosticArray>> diag_s;
    std::uint8_t teleop_controller = 3;
    std::uint8_t teleop_gait = hexapod_msgs::msg::GaitCommand_Constants::GAIT_TRIPOD;
    bool teleop_walking = false;  // the last key was a walk key: the walk's lease is renewed
    std::uint32_t teleop_walk_id = 0;  // the walk the renewals (RENEW with its id) extend
    bool teleop_confirmed = false;     // its acceptance seen in GaitState
    // The walk the keys ask for: w the paper's step straight ahead; a/d turn on the spot, z/c step
    // sideways, e/x walk forward/back by velocity (m/s, rad/s in base_link).
    std::uint8_t teleop_motion = hexapod_msgs::msg::GaitCommand_Constants::MOTION_STEP;
    double teleop_vx = 0.0, teleop_vy = 0.0, teleop_wz = 0.0;
    auto next_renewal = std::chrono::steady_clock::now();
    std::mt19937 ids(std::random_device{}());

    const auto t0 = std::chrono::steady_clock::now();
    auto next_view = t0;
    // One JSON line per view; elapsed_s (s since the monitor started) lets a reader take rates
    // between any two lines on the monitor's own clock.
    auto print_json = [&](std::chrono::steady_clock::time_point at) {
      nlohmann::json j = st.to_json();
      j["elapsed_s"] = std::chrono::duration<double>(at - t0).count();
      j["samples_rejected"] = rejections_json(ctx.rejections());
      std::printf("%s\n", j.dump().c_str());
    };
    int rc = kExitOk;
    for (;;) {
      if (waiter.wait(std::chrono::milliseconds(50)) == dds::WaitResult::kStopped) break;
      js_s.clear(); imu_s.clear(); cmd_s.clear(); stab_s.clear(); gait_s.clear(); diag_s.clear();
      auto count = [](TopicStats& ts, std::size_t n) { ts.count += n; ts.window_count += n; };
      count(st.joint_states, js.take_all(js_s));
      count(st.imu, imu.take_all(imu_s));
      count(st.joint_commands, cmd.take_all(cmd_s));
      count(st.stability, stab.take_all(stab_s));
      count(st.gait_state, gait.take_all(gait_s));
      for (const auto& g : gait_s) {  // once accepted, another sender's command or a refusal ends teleop's walk
        const bool ours = g.data.last_command_id() == teleop_walk_id;
        if (ours && g.data.last_command_accepted()) teleop_confirmed = true;
        if (teleop_walking && ((ours && !g.data.last_command_accepted()) || (!ours && teleop_confirmed && g.data.last_command_accepted())))
          teleop_walking = false;
      }
      count(st.diagnostics, diag.take_all(diag_s));
      if (!imu_s.empty()) {
        imu_roll_pitch_deg(imu_s.back().data, st.roll_deg, st.pitch_deg);
        st.have_imu = true;
      }
      for (const auto& s : stab_s) {
        if (rec != nullptr) record(rec, s.data, dds::sequence_number(s.info));
        if (hexapod::is_walking(s.data.phase())) st.min_margin = std::min(st.min_margin, s.data.stability_margin());
      }
      if (!stab_s.empty()) {
        st.last_stability = stab_s.back().data;
        st.have_stability = true;
      }
      if (!gait_s.empty()) {
        st.last_gait = gait_s.back().data;
        st.have_gait = true;
      }
      for (const auto& d : diag_s) st.update_diagnostics(d.data);
      if (term && term->ok()) {
        const int k = term->key();
        std::int32_t command = -1;
        if (k == 'q') break;
        if (k == 't') command = 0;
        if (k == 'w') command = 1;
        auto by_velocity = [&](double vx, double vy, double wz) {
          command = 1;
          teleop_motion = hexapod_msgs::msg::GaitCommand_Constants::MOTION_VELOCITY;
          teleop_vx = vx;
          teleop_vy = vy;
          teleop_wz = wz;
        };
        if (k == 'w') teleop_motion = hexapod_msgs::msg::GaitCommand_Constants::MOTION_STEP;
        if (k == 'e') by_velocity(0.03, 0.0, 0.0);
        if (k == 'x') by_velocity(-0.03, 0.0, 0.0);
        if (k == 'a') by_velocity(0.0, 0.0, 0.3);
        if (k == 'd') by_velocity(0.0, 0.0, -0.3);
        if (k == 'z') by_velocity(0.0, 0.03, 0.0);
        if (k == 'c') by_velocity(0.0, -0.03, 0.0);
        if (k == 's') command = 2;
        if (k == 'r') command = 3;
        if (k >= '0' && k <= '3') teleop_controller = static_cast<std::uint8_t>(k - '0');
        if (k == 'g') teleop_gait = static_cast<std::uint8_t>((teleop_gait + 1) % 3);  // for the next walk key
        // Teleop's walk is a lease renewed while the monitor runs: a monitor that dies or loses
        // the link stops the robot within kTeleopLease and the gait's next safe phase.
        const auto now_key = std::chrono::steady_clock::now();
        if (command >= 0) teleop_walking = command == 1;
        const bool renewal = command < 0 && teleop_walking && now_key >= next_renewal;
        if (renewal) command = hexapod_msgs::msg::GaitCommand_Constants::RENEW;
        if (command == 1 || renewal) next_renewal = now_key + kTeleopRenewal;
        if (command >= 0) {
          hexapod_msgs::msg::GaitCommand c;
          c.header().stamp(dds::ros_now());
          c.command(static_cast<std::uint8_t>(command));
          c.step_length(walk.step_length);
          c.step_height(walk.step_height);
          c.period(walk.period);
          c.controller(teleop_controller);
          if (!renewal) c.command_id(static_cast<std::uint32_t>(ids()) | 1u);
          else c.command_id(teleop_walk_id);
          if (command == 1) {
            teleop_walk_id = c.command_id();
            teleop_confirmed = false;
          }
          c.lease_duration(command == 1 || renewal ? kTeleopLease : 0.0);
          c.motion(teleop_motion);
          c.linear_x(teleop_vx);
          c.linear_y(teleop_vy);
          c.angular_z(teleop_wz);
          c.gait(teleop_gait);
          teleop_writer->write(c);
        }
      }
      const auto now = std::chrono::steady_clock::now();
      if (now >= next_view) {
        auto status = [](TopicStats& ts, const dds::ReaderStatus& rs) {
          ts.deadline_missed = rs.deadline_missed;
          ts.lost = rs.samples_lost;
          ts.rejected = rs.samples_rejected;
          ts.matched = rs.matched_writers;
        };
        status(st.joint_states, js.status());
        status(st.imu, imu.status());
        status(st.joint_commands, cmd.status());
        status(st.stability, stab.status());
        status(st.gait_state, gait.status());
        status(st.diagnostics, diag.status());
        st.update_rates(std::chrono::duration<double>(now - t0).count());
        next_view = now + std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(refresh));
        if (json) {
          print_json(now);
        } else {
          std::printf("\033[H\033[2J%s", st.render().c_str());
          if (teleop) {
            std::printf("\nkeys: w walk  e/x forward/back  a/d turn  z/c sideways  g gait (%s)  s stop  t stand  r relax  "
                        "0-3 controller (%s)  q quit\n", gait_name(teleop_gait), controller_name(teleop_controller));
            if (teleop_motion == hexapod_msgs::msg::GaitCommand_Constants::MOTION_VELOCITY)
              std::printf("teleop velocity: %+.3f m/s forward, %+.3f m/s left, %+.2f rad/s\n", teleop_vx, teleop_vy, teleop_wz);
          }
        }
        std::fflush(stdout);
      }
      const double elapsed = std::chrono::duration<double>(now - t0).count();
      if (samples > 0 && st.stability.count >= samples) break;
      if (common.duration > 0.0 && elapsed >= common.duration) {
        if (samples > 0 && st.stability.count < samples) rc = kExitTimeout;
        break;
      }
    }
    if (json) print_json(std::chrono::steady_clock::now());
    if (rec != nullptr) std::fclose(rec);
    return rc;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hexapod_monitor: %s\n", e.what());
    return kExitConfig;
  }
}
