// hexapod_safe_stop_matrix: what the robot does when its control service dies mid-step (issue "A
// real robot when things go wrong", item 4). For each slope and each of N moments of the gait
// cycle: a fresh gateway (--backend sim) and control service (fuzzy), STAND, a walk renewed by
// hexapod_cmd walk --for, two gait cycles, then SIGKILL to the control at the moment; the
// gateway's own stop (HOLD, then SAFE) is watched on the ground truth for --watch seconds:
//   overturned     the simulator's latch (tilt past 45 deg or the chest on the ground)
//   true margin    the COM projected along gravity against the feet in contact, its minimum, m
//   slip           the largest horizontal travel of a foot while it stays in contact, m (feet in
//                  the world from the chest's true pose and forward kinematics of the joint states)
// The same slip over one cycle of the walk before the kill (walk_slip), and with --resume over the
// first --watch seconds after a new control service stands the robot and walks again
// (resume_slip: item 7, feet that stay put when the tripod resumes from a hold).
// One JSON line per case on stdout. Real processes, on ROS_DOMAIN_ID.
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "hexapod/core/kinematics.hpp"
#include "hexapod/dds/context.hpp"
#include "hexapod/proc/child_process.hpp"
#include "hexapod_msgs/msg/GaitState.h"
#include "hexapod_msgs/msg/SimTruth.h"

namespace {

using Clock = std::chrono::steady_clock;
using hexapod::proc::ChildProcess;
namespace topics = hexapod::dds::topics;
namespace profiles = hexapod::dds::profiles;

double now_s(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
double stamp_s(const builtin_interfaces::msg::Time& t) { return t.sec() + 1e-9 * t.nanosec(); }
// mm with one decimal, or null (JSON has no infinity): no sample, or no foot down.
std::string mm(double m) {
  if (!std::isfinite(m)) return "null";
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", 1e3 * m);
  return b;
}

struct Case {
  double slope = 0.0, phase = 0.0;  // phase: share of the gait cycle after a step 2 began
  bool walked = false, overturned = false;
  double margin_before = INFINITY, min_margin = INFINITY, slip = 0.0;
  int no_foot_down = 0;  // truth samples with no foot in contact (margin -inf)
  std::string cause;
  double walk_slip = NAN, resume_slip = NAN, resume_min_margin = NAN;
};

// What the ground truth and the joint states say over a window: margin, overturn, foot slip.
struct Watch {
  double min_margin = INFINITY, slip = 0.0;
  int no_foot_down = 0;
  bool overturned = false;
  std::string cause;
};

class Matrix {
 public:
  Matrix(std::string apps, std::string profile, double period, double watch, bool resume)
      : apps_(std::move(apps)), profile_(std::move(profile)), period_(period), watch_(watch), resume_(resume),
        model_(hexapod::load_robot_model(HEXAPOD_DEFAULT_ROBOT_FILE)) {}

  Case run(double slope, double phase) {
    Case c;
    c.slope = slope;
    c.phase = phase;
    hexapod::dds::ContextOptions o;
    o.qos_file = HEXAPOD_DEFAULT_QOS_FILE;
    o.participant_profile = profile_;
    hexapod::dds::Context ctx(o);
    auto gait = ctx.create_reader<hexapod_msgs::msg::GaitState>(topics::kGaitState, profiles::kState.reader);
    auto truth = ctx.create_reader<hexapod_msgs::msg::SimTruth>(topics::kSimTruth, profiles::kSensorStream.reader);
    auto states = ctx.create_reader<sensor_msgs::msg::JointState>(topics::kJointStates, profiles::kSensorStream.reader);
    ChildProcess gateway({apps_ + "/hexapod_gateway", "--profile", profile_, "--log-level", "warn", "--backend", "sim", "--slope-deg",
                          std::to_string(slope)},
                         logs("gateway.log"));
    auto control = std::make_unique<ChildProcess>(
        std::vector<std::string>{apps_ + "/hexapod_control", "--profile", profile_, "--log-level", "warn", "--controller", "fuzzy"},
        logs("control.log"));
    if (!cmd({"stand", "--controller", "fuzzy", "--timeout", "10"})) return c;
    std::this_thread::sleep_for(std::chrono::milliseconds(2000));  // the stand-up's motion (no "done" signal)
    if (phase < 0.0) return with(c, watch(watch_, truth, states));  // the noise floor: standing, nothing killed
    ChildProcess walker({apps_ + "/hexapod_cmd", "walk", "--profile", profile_, "--log-level", "warn", "--controller", "fuzzy",
                         "--gait-period", std::to_string(period_), "--for", "600"},
                        logs("walker.log"));
    // The moment: `phase` of a cycle after the third step 2 began.
    const auto t0 = Clock::now();
    hexapod_msgs::msg::GaitState g;
    int step2_starts = 0, last_phase = -1;
    double step2_at = -1.0;
    while (now_s(t0) < 20.0 && step2_starts < 3) {
      while (gait.take_latest(g)) {
        if (g.phase() == 2 && last_phase != 2) {
          ++step2_starts;
          step2_at = now_s(t0);
        }
        last_phase = g.phase();
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    if (step2_starts < 3) return c;
    c.walked = true;
    const Watch walking = watch(period_, truth, states);  // one cycle: the walk's own slip
    c.walk_slip = walking.slip;
    c.margin_before = walking.min_margin;
    // The next cycle, at `phase` of it (its step 2 began a cycle after the one counted).
    const double kill_at = step2_at + period_ * (1.0 + std::ceil((now_s(t0) - step2_at) / period_ - 1.0) + phase);
    while (now_s(t0) < kill_at) std::this_thread::sleep_for(std::chrono::microseconds(500));
    control->signal(SIGKILL);
    control.reset();
    c = with(c, watch(watch_, truth, states));
    walker.kill_now();
    if (resume_) {  // a new control stands the robot and walks on: do the feet stay put?
      ChildProcess again({apps_ + "/hexapod_control", "--profile", profile_, "--log-level", "warn", "--controller", "fuzzy"},
                         logs("control2.log"));
      bool stood = false;
      for (const auto end = Clock::now() + std::chrono::seconds(10); !stood && Clock::now() < end;)
        stood = cmd({"stand", "--controller", "fuzzy", "--timeout", "10"});
      if (stood) {
        ChildProcess walker2({apps_ + "/hexapod_cmd", "walk", "--profile", profile_, "--log-level", "warn", "--controller",
                              "fuzzy", "--gait-period", std::to_string(period_), "--for", "600"},
                             logs("walker2.log"));
        const Watch resumed = watch(watch_, truth, states);
        c.resume_slip = resumed.slip;
        c.resume_min_margin = resumed.min_margin;
      }
    }
    gateway.terminate(std::chrono::milliseconds(3000));
    return c;
  }

 private:
  static hexapod::proc::SpawnOptions logs(const std::string& f) {
    return {{}, "/tmp/hexapod_safe_stop_" + f, "/tmp/hexapod_safe_stop_" + f};
  }
  static Case with(Case c, const Watch& w) {
    c.min_margin = w.min_margin;
    c.slip = w.slip;
    c.no_foot_down = w.no_foot_down;
    c.overturned = w.overturned;
    c.cause = w.cause;
    return c;
  }
  // Watches `seconds` of the ground truth: feet in the world while in contact, the margin.
  Watch watch(double seconds, hexapod::dds::Reader<hexapod_msgs::msg::SimTruth>& truth,
              hexapod::dds::Reader<sensor_msgs::msg::JointState>& states) {
    Watch c;
    const auto t0 = Clock::now();
    std::map<double, hexapod_msgs::msg::SimTruth> by_stamp;  // the truth of each joint-state stamp
    hexapod_msgs::msg::SimTruth t;
    std::array<bool, hexapod::kLegs> touching{};
    std::array<Eigen::Vector2d, hexapod::kLegs> touched_at{};
    sensor_msgs::msg::JointState js;
    while (now_s(t0) < seconds) {
      while (truth.take_latest(t)) {
        by_stamp[stamp_s(t.header().stamp())] = t;
        if (std::isfinite(t.true_margin_m())) c.min_margin = std::min(c.min_margin, t.true_margin_m());
        else ++c.no_foot_down;
        if (t.overturned() && !c.overturned) {
          c.overturned = true;
          c.cause = t.overturn_cause();
        }
      }
      while (states.take_latest(js)) {
        const auto it = by_stamp.find(stamp_s(js.header().stamp()));
        if (it == by_stamp.end() || js.position().size() != hexapod::kJoints) continue;
        const auto& tr = it->second;
        const Eigen::Quaterniond R(tr.body_orientation()[0], tr.body_orientation()[1], tr.body_orientation()[2], tr.body_orientation()[3]);
        const Eigen::Vector3d chest(tr.body_position()[0], tr.body_position()[1], tr.body_position()[2]);
        for (std::size_t i = 0; i < hexapod::kLegs; ++i) {
          const auto q = hexapod::LegAngles{js.position()[3 * i], js.position()[3 * i + 1], js.position()[3 * i + 2]};
          const Eigen::Vector2d foot = (chest + R * hexapod::foot_position(model_.legs[i], q)).head<2>();
          if (!tr.foot_contact()[i]) {
            touching[i] = false;
          } else if (!touching[i]) {
            touching[i] = true;
            touched_at[i] = foot;
          } else {
            c.slip = std::max(c.slip, (foot - touched_at[i]).norm());
          }
        }
        by_stamp.erase(by_stamp.begin(), it);
      }
      std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
    return c;
  }

  bool cmd(std::vector<std::string> args) {
    args.insert(args.begin(), apps_ + "/hexapod_cmd");
    args.insert(args.end(), {"--profile", profile_, "--log-level", "warn"});
    ChildProcess p(args, hexapod::proc::SpawnOptions{{}, "/tmp/hexapod_safe_stop_cmd.log", "/tmp/hexapod_safe_stop_cmd.log"});
    return p.wait(std::chrono::seconds(30)).value_or(-1) == 0;
  }
  std::string apps_, profile_;
  double period_, watch_;
  bool resume_;
  hexapod::RobotModel model_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hexapod_safe_stop_matrix: the control service killed at N moments of the gait cycle on each slope; "
               "overturn, true margin and foot slip of the gateway's stop (bench tool, real processes, MuJoCo)"};
  std::string apps = HEXAPOD_APPS_DIR, profile = "hexapod_participant_loopback";
  std::vector<double> slopes{0.0, 18.0, 26.0};
  int moments = 20;
  double period = 1.6, watch = 4.0;
  bool resume = false;
  app.add_option("--apps", apps, "Directory of hexapod_gateway, hexapod_control and hexapod_cmd")->capture_default_str();
  app.add_option("--profile", profile, "Participant profile of every process")->capture_default_str();
  app.add_option("--slopes", slopes, "Inclines, deg")->capture_default_str();
  app.add_option("--moments", moments, "Moments per gait cycle at which the control is killed")->capture_default_str()->check(CLI::Range(1, 100));
  app.add_option("--gait-period", period, "Gait cycle, s")->capture_default_str()->check(CLI::Range(0.4, 5.0));
  app.add_option("--watch", watch, "Seconds of the gateway's stop watched after the kill")->capture_default_str()->check(CLI::Range(1.0, 30.0));
  app.add_flag("--resume", resume, "After the stop, a new control stands the robot and walks: foot slip of the resumed walk");
  app.footer("Environment: ROS_DOMAIN_ID (use one no other robot is on). One JSON line per case; exit 0, 64 bad command line.");
  CLI11_PARSE(app, argc, argv);
  Matrix m(apps, profile, period, watch, resume);
  for (double slope : slopes)
    for (int k = -1; k < moments; ++k) {  // -1: standing, nothing killed (the measurement's noise floor)
      const Case c = m.run(slope, k < 0 ? -1.0 : static_cast<double>(k) / moments);
      std::printf("{\"slope_deg\": %.1f, \"phase\": %.3f, \"walked\": %s, \"overturned\": %s, \"cause\": \"%s\", "
                  "\"margin_before_mm\": %s, \"min_margin_mm\": %s, \"no_foot_down_samples\": %d, \"slip_mm\": %s, "
                  "\"walk_slip_mm\": %s, \"resume_slip_mm\": %s, \"resume_min_margin_mm\": %s}\n",
                  c.slope, c.phase, c.walked ? "true" : "false", c.overturned ? "true" : "false", c.cause.c_str(),
                  mm(c.margin_before).c_str(), mm(c.min_margin).c_str(), c.no_foot_down, mm(c.slip).c_str(),
                  mm(c.walk_slip).c_str(), mm(c.resume_slip).c_str(), mm(c.resume_min_margin).c_str());
      std::fflush(stdout);
    }
  return 0;
}
