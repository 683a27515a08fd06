// Reliability: kill -9 of the gateway or the control service, 20 times at random moments
// of a walk. Each round: the survivor reaches its safe state within its deadline budget, the
// restarted service takes the walk up again, and in the end the killed processes' shared-memory
// segments are gone from /dev/shm. The seed is printed; HEXAPOD_KILL_SEED=N repeats a run and
// HEXAPOD_KILL_ROUNDS=N sets the number of rounds (the long form, docs/reliability-faults.md).
// Over UDP (as the other system tests) and, shorter, with shared memory, where Fast DDS 2.9 is slow
// to recover a restarted peer and the /dev/shm files are checked.
#include <dirent.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <regex>
#include <set>
#include <thread>

#include "hexapod/core/kinematics.hpp"
#include "hexapod/core/percentile.hpp"
#include "robot_fixture.hpp"

namespace hexapod::system_test {
namespace {


constexpr double kPeriodMs = 20.0;     // the services' default loop period
constexpr double kSafeTimeoutS = 0.3;  // gateway --safe-timeout for this test (default 1 s)
// Budgets: each state change within one requested deadline (3 periods, 60 ms) after its
// threshold, the slack for a loaded 2-core machine. Control: fault once the sensors are silent
// for 3 periods (the check runs once a period): by 120 ms, as in test_loop.cpp. Gateway: hold once
// commands are silent for 3 periods, by 120 ms; safe after --safe-timeout, by 60 ms more; then a
// rate-limited move to the standing pose.
constexpr double kControlFaultBudgetMs = 6 * kPeriodMs;
constexpr double kGatewayHoldBudgetMs = 6 * kPeriodMs;
constexpr double kGatewaySafeBudgetMs = 1e3 * kSafeTimeoutS + 3 * kPeriodMs;
constexpr double kStandPoseBudgetMs = 1e3 * kSafeTimeoutS + 1500.0;

std::uint64_t env_or(const char* name, std::uint64_t fallback) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' ? std::strtoull(v, nullptr, 10) : fallback;
}

// The /dev/shm/fastrtps_* files a process has open: its own segments and their lock files, and
// the ports it listens on (Fast DDS keeps the "_el" lock file of each open).
std::set<std::string> shm_files_of(pid_t pid) {
  std::set<std::string> files;
  const std::string dir = "/proc/" + std::to_string(pid) + "/fd";
  DIR* d = ::opendir(dir.c_str());
  if (d == nullptr) return files;
  while (const dirent* e = ::readdir(d)) {
    char target[512];
    const ssize_t n = ::readlink((dir + "/" + e->d_name).c_str(), target, sizeof target - 1);
    if (n <= 0) continue;
    target[n] = '\0';
    if (std::string(target).rfind("/dev/shm/fastrtps_", 0) == 0) files.insert(target);
  }
  ::closedir(d);
  return files;
}

bool exists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0;
}

std::size_t count_fastrtps_files() {
  std::size_t n = 0;
  DIR* d = ::opendir("/dev/shm");
  if (d == nullptr) return 0;
  while (const dirent* e = ::readdir(d)) n += std::string(e->d_name).find("fastrtps_") != std::string::npos ? 1 : 0;
  ::closedir(d);
  return n;
}

double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

double percentile(const std::vector<double>& v, double p) { return hexapod::percentile(v, p / 100.0); }  // p in %

class KillStorm : public RobotFixture {
 protected:
  void SetUp() override {
    profile_ = storm_profile();
    safe_timeout_ = std::to_string(kSafeTimeoutS);
    RobotFixture::SetUp();
    standing_pose(model_, stand_);
    make_readers();
  }

  void make_readers() {
    gait_ = std::make_unique<dds::Reader<hexapod_msgs::msg::GaitState>>(
        ctx_->create_reader<hexapod_msgs::msg::GaitState>(topics::kGaitState, profiles::kState.reader));
    stability_ = std::make_unique<dds::Reader<hexapod_msgs::msg::StabilityState>>(
        ctx_->create_reader<hexapod_msgs::msg::StabilityState>(topics::kStability, profiles::kState.reader));
    commands_ = std::make_unique<dds::Reader<hexapod_msgs::msg::JointCommand>>(
        ctx_->create_reader<hexapod_msgs::msg::JointCommand>(topics::kJointCommands, profiles::kCommandStream.reader));
    states_ = std::make_unique<dds::Reader<sensor_msgs::msg::JointState>>(
        ctx_->create_reader<sensor_msgs::msg::JointState>(topics::kJointStates, profiles::kSensorStream.reader));
  }

  virtual const char* storm_profile() const { return "hexapod_participant_loopback"; }
  virtual std::chrono::seconds recovery_limit() const { return std::chrono::seconds(15); }
  virtual bool recovery_required() const { return true; }

  // After a restart that did not recover: a failure where recovery is required. Where it is only
  // measured (shared memory), counted, and the storm goes on from a fresh pair of services, so
  // that every round's budgets are still checked; a fresh pair that does not walk either fails.
  // False: stop.
  bool recovered(bool ok, std::size_t round) {
    if (ok) return true;
    ++not_recovered_;
    std::printf("round %2zu: NOT walking again within %lld s: %s\n", round, static_cast<long long>(recovery_limit().count()),
                last_reason_.c_str());
    if (recovery_required()) {
      ADD_FAILURE() << "no recovery in round " << round << ": " << last_reason_ << "\n" << gateway_->stderr_text()
                    << control_->stderr_text();
      return false;
    }
    for (Child* c : {gateway_.get(), control_.get()}) c->signal(SIGTERM);
    for (Child* c : {gateway_.get(), control_.get()}) c->wait(std::chrono::seconds(5));
    gateway_.reset();
    control_.reset();
    // The test's own participant too: it lived through the kills, and over shared memory the
    // stale state is as likely its own (seen once in a full suite run: it got no joint command
    // of the fresh pair for 15 s, while the services' defect is the one docs/topics-and-qos.md
    // states). A fresh observer is what a fresh pair is judged by.
    gait_.reset();
    stability_.reset();
    commands_.reset();
    states_.reset();
    gait_writer_.reset();
    verdicts_.reset();
    dds::ContextOptions o;
    o.qos_file = HEXAPOD_DEFAULT_QOS_FILE;
    o.participant_profile = profile_;
    ctx_ = std::make_unique<dds::Context>(o);
    make_readers();
    start_gateway();
    start_control();
    if (recover(true)) {
      std::printf("round %2zu: both services restarted: walking again\n", round);
      return true;
    }
    ADD_FAILURE() << "round " << round << ": a fresh gateway and control did not walk either: " << last_reason_;
    return false;
  }

  void storm(std::size_t rounds);

  // SIGTERM, not the Child's SIGKILL: the services delete their entities and their shared memory.
  void TearDown() override {
    for (Child* c : {gateway_.get(), control_.get()})
      if (c != nullptr) c->signal(SIGTERM);
    for (Child* c : {gateway_.get(), control_.get()})
      if (c != nullptr) c->wait(std::chrono::seconds(5));
  }

  // Stand (when relaxed) and walk, retried while the control service refuses for missing data
  // (just restarted gateway) or has not matched yet; true once the walk is accepted.
  bool walk(bool stand_first, Clock::time_point end) {
    while (Clock::now() < end) {
      if (stand_first) {
        const auto v = send_gait(0, 1, ++id_, 0.8, milliseconds(1000));
        if (!v || !v->first) {
          std::this_thread::sleep_for(milliseconds(50));
          continue;
        }
        stand_first = false;
      }
      const auto v = send_gait(1, 1, ++id_, 0.8, milliseconds(1000));
      if (v && v->first) return true;
      if (v) last_reason_ = v->second;
      std::this_thread::sleep_for(milliseconds(50));
    }
    return false;
  }

  // Walk until walking() confirms it: a restarted service's first seconds may still hold on a
  // gap in the data (counted in retries_). True within recovery_limit().
  bool recover(bool stand_first) {
    const auto end = Clock::now() + recovery_limit();
    while (Clock::now() < end) {
      if (!walk(stand_first, end)) return false;
      if (walking()) return true;
      ++retries_;
      stand_first = false;  // a hold keeps the stance: walk is enough
    }
    return false;
  }

  // Walking again: at least 10 joint commands and a walking phase (steps 2-4) within 2 s.
  bool walking() {
    hexapod_msgs::msg::JointCommand c;
    hexapod_msgs::msg::StabilityState s;
    while (commands_->take_latest(c)) {
    }
    int n = 0;
    bool phase_ok = false;
    const auto end = Clock::now() + std::chrono::seconds(2);
    while (Clock::now() < end && (n < 10 || !phase_ok)) {
      if (commands_->take_latest(c)) ++n;  // best effort, keep last 1: samples, not every one
      if (stability_->take_latest(s)) phase_ok = s.phase() >= 2 && s.phase() <= 4;
      std::this_thread::sleep_for(milliseconds(5));
    }
    if (n < 10 || !phase_ok) {
      hexapod_msgs::msg::GaitState g;
      while (gait_->take_latest(g)) {
      }
      std::printf("  not walking yet: %d joint commands, stability phase %u, gait fault '%s'\n", n, s.phase(),
                  g.fault_reason().c_str());
    }
    return n >= 10 && phase_ok;
  }

  double distance_from_stand(const sensor_msgs::msg::JointState& js) const {
    double d = 0.0;
    for (std::size_t k = 0; k < kJoints; ++k) d = std::max(d, std::abs(js.position()[k] - stand_[k]));
    return d;
  }

  // The gateway's own log of its mode changes: "-> hold (63 ms since the last one)". Returns the
  // silence it reports for the n-th change to `mode`, or -1 when there is none yet.
  double gateway_reported_ms(const std::string& mode, std::size_t n) const {
    const std::string log = gateway_->stderr_text();
    const std::regex re("-> " + mode + " \\(([0-9]+) ms since");
    std::size_t i = 0;
    for (auto it = std::sregex_iterator(log.begin(), log.end(), re); it != std::sregex_iterator(); ++it, ++i)
      if (i == n) return std::stod((*it)[1]);
    return -1.0;
  }
  std::size_t gateway_changes_to(const std::string& mode) const {
    const std::string log = gateway_->stderr_text();
    const std::regex re("-> " + mode + " \\(");
    return static_cast<std::size_t>(std::distance(std::sregex_iterator(log.begin(), log.end(), re), std::sregex_iterator()));
  }

  const RobotModel model_ = load_robot_model(HEXAPOD_DEFAULT_ROBOT_FILE);
  JointVector stand_{};
  std::uint32_t id_ = 1000;
  std::string last_reason_;
  int retries_ = 0, not_recovered_ = 0;
  std::unique_ptr<dds::Reader<hexapod_msgs::msg::GaitState>> gait_;
  std::unique_ptr<dds::Reader<hexapod_msgs::msg::StabilityState>> stability_;
  std::unique_ptr<dds::Reader<hexapod_msgs::msg::JointCommand>> commands_;
  std::unique_ptr<dds::Reader<sensor_msgs::msg::JointState>> states_;
};

// Shared memory between the services, as hexapod_participant_shm has on one host, for every
// participant (one on UDP only discovered only some of them).
class KillStormSharedMemory : public KillStorm {
 protected:
  const char* storm_profile() const override { return "hexapod_participant_loopback_shm"; }
  // With shared memory a restarted service's data took 1.4-3.4 s to reach its peer here, and in
  // some rounds not within 40 s: probably Fast DDS 2.9 resetting the dead owner's port while the
  // peer still writes into the old one (docs/reliability-faults.md). Measured and printed, not
  // asserted: a round without recovery restarts both services and the storm goes on; every
  // round's budgets and /dev/shm are asserted. 15 s, as over UDP: 4x the slowest recovery seen,
  // and one that took longer did not come within 40 s either.
  std::chrono::seconds recovery_limit() const override { return std::chrono::seconds(15); }
  bool recovery_required() const override { return false; }
};

TEST_F(KillStorm, TwentyKillsAtRandomMomentsEachSafeWithinBudgetAndRecovered) { storm(env_or("HEXAPOD_KILL_ROUNDS", 20)); }

TEST_F(KillStormSharedMemory, SixKillsSafeWithinBudgetNoSegmentsLeftRecoveryMeasured) {
  storm(env_or("HEXAPOD_KILL_SHM_ROUNDS", 6));
}

void KillStorm::storm(std::size_t rounds) {
  const std::uint64_t seed = env_or("HEXAPOD_KILL_SEED", std::random_device{}());
  std::printf("kill storm on %s: seed %llu, %zu rounds (HEXAPOD_KILL_SEED=%llu repeats it)\n", profile_.c_str(),
              static_cast<unsigned long long>(seed), rounds, static_cast<unsigned long long>(seed));
  RecordProperty("seed", std::to_string(seed));
  std::mt19937_64 rng(seed);
  // Half the rounds kill each service, in a random order, each at a random moment of the walk.
  std::vector<char> victims(rounds);
  for (std::size_t r = 0; r < rounds; ++r) victims[r] = r % 2 == 0 ? 'g' : 'c';
  std::shuffle(victims.begin(), victims.end(), rng);
  std::uniform_int_distribution<int> delay_ms(100, 600);

  const std::size_t shm_before = count_fastrtps_files();
  start_gateway();
  start_control();
  ASSERT_TRUE(recover(true)) << last_reason_ << "\n" << gateway_->stderr_text() << control_->stderr_text();

  std::vector<double> fault_ms, hold_ms, safe_ms, stand_ms, recover_ms;
  std::set<std::string> killed_files;  // shared-memory files the killed processes had open
  const auto started = Clock::now();
  std::size_t done = 0;
  for (std::size_t r = 0; r < rounds; ++r) {
    std::this_thread::sleep_for(milliseconds(delay_ms(rng)));  // a random moment of the walk: the time is the point
    SCOPED_TRACE("round " + std::to_string(r) + " kills the " + (victims[r] == 'g' ? "gateway" : "control service"));
    if (victims[r] == 'g') {
      hexapod_msgs::msg::GaitState g;
      while (gait_->take_latest(g)) {
      }
      for (const auto& f : shm_files_of(gateway_->pid())) killed_files.insert(f);
      gateway_->signal(SIGKILL);
      const auto killed = Clock::now();
      bool fault = false;
      while (!fault && ms_since(killed) < 3000.0) {
        while (gait_->take_latest(g)) fault = fault || (g.fault() && g.phase() == 5);
        std::this_thread::sleep_for(milliseconds(1));
      }
      const double ms = ms_since(killed);
      ASSERT_TRUE(fault) << control_->stderr_text();
      EXPECT_NE(g.fault_reason().find("missed"), std::string::npos) << g.fault_reason();
      EXPECT_LT(ms, kControlFaultBudgetMs);
      fault_ms.push_back(ms);
      gateway_.reset();  // reaps it; its log file goes with it
      sensor_msgs::msg::JointState js;
      while (states_->take_latest(js)) {
      }
      const auto restarted = Clock::now();
      start_gateway();
      while (!states_->take_latest(js) && ms_since(restarted) < 10000.0) std::this_thread::sleep_for(milliseconds(2));
      const double data_ms = ms_since(restarted);
      const bool back = recover(false);
      if (!recovered(back, r)) break;
      if (back) recover_ms.push_back(ms_since(restarted));
      std::printf("round %2zu: gateway killed -> control fault in %5.1f ms; restarted, joint states after %4.0f ms, "
                  "walking after %4.0f ms\n", r, ms, data_ms, back ? recover_ms.back() : -1.0);
    } else {
      const std::size_t holds = gateway_changes_to("hold"), safes = gateway_changes_to("safe");
      for (const auto& f : shm_files_of(control_->pid())) killed_files.insert(f);
      control_->signal(SIGKILL);
      const auto killed = Clock::now();
      sensor_msgs::msg::JointState js;
      double error = 1.0;
      while (error > 1e-3 && ms_since(killed) < 5000.0) {
        if (states_->take_latest(js) && js.position().size() == kJoints) error = distance_from_stand(js);
        std::this_thread::sleep_for(milliseconds(2));
      }
      const double stand_at = ms_since(killed);
      EXPECT_LE(error, 1e-3);
      EXPECT_LT(stand_at, kStandPoseBudgetMs);
      // The gateway logs each mode change with the silence it measured; wait for the lines.
      const auto log_end = Clock::now() + std::chrono::seconds(2);
      while ((gateway_changes_to("hold") <= holds || gateway_changes_to("safe") <= safes) && Clock::now() < log_end)
        std::this_thread::sleep_for(milliseconds(10));
      const double hold = gateway_reported_ms("hold", holds), safe = gateway_reported_ms("safe", safes);
      ASSERT_GE(hold, 0.0) << gateway_->stderr_text();
      ASSERT_GE(safe, 0.0) << gateway_->stderr_text();
      EXPECT_LE(hold, kGatewayHoldBudgetMs);
      EXPECT_GE(safe, 1e3 * kSafeTimeoutS);  // held first (the log rounds to 1 ms)
      EXPECT_LE(safe, kGatewaySafeBudgetMs);
      hold_ms.push_back(hold);
      safe_ms.push_back(safe);
      stand_ms.push_back(stand_at);
      control_.reset();
      const auto restarted = Clock::now();
      start_control();  // starts relaxed: stand, then walk
      const bool back = recover(true);
      if (!recovered(back, r)) break;
      if (back) recover_ms.push_back(ms_since(restarted));
      std::printf("round %2zu: control killed -> gateway hold at %3.0f ms, safe at %3.0f ms, standing pose at %4.0f ms; "
                  "restarted, walking after %4.0f ms\n", r, hold, safe, stand_at, back ? recover_ms.back() : -1.0);
    }
    ++done;
  }
  const double total_s = ms_since(started) / 1e3;

  // Stale shared memory: every segment file a killed process had open is gone (Fast DDS, or our
  // start-up clean-up, removed it) unless a live process still uses it (a shared port).
  std::set<std::string> live;
  for (const pid_t p : {gateway_->pid(), control_->pid()})
    for (const auto& f : shm_files_of(p)) live.insert(f);
  std::vector<std::string> stale;
  for (const auto& f : killed_files)
    if (live.count(f) == 0 && exists(f)) stale.push_back(f);
  const std::size_t shm_after = count_fastrtps_files();
  std::printf("shared memory: %zu files the killed processes had open, %zu still there and unused; "
              "/dev/shm fastrtps_* files: %zu before, %zu after (with the two live services)\n",
              killed_files.size(), stale.size(), shm_before, shm_after);
  if (profile_.find("shm") != std::string::npos) {  // otherwise there is nothing to find
    EXPECT_FALSE(killed_files.empty()) << "the services used no shared memory: the check would prove nothing";
  }
  EXPECT_TRUE(stale.empty()) << stale.size() << " stale, e.g. " << (stale.empty() ? "" : stale.front());

  std::printf("kill storm: %zu of %zu rounds in %.1f s\n", done, rounds, total_s);
  EXPECT_EQ(done, rounds) << "the storm ended early: the later rounds' budgets were never checked";
  std::printf("  gateway killed -> control fault: p50 %.1f ms, max %.1f ms (budget %.0f)\n", percentile(fault_ms, 50),
              percentile(fault_ms, 100), kControlFaultBudgetMs);
  std::printf("  control killed -> gateway hold: p50 %.0f ms, max %.0f ms (budget %.0f); safe: p50 %.0f, max %.0f ms "
              "(budget %.0f); standing pose: p50 %.0f, max %.0f ms (budget %.0f)\n",
              percentile(hold_ms, 50), percentile(hold_ms, 100), kGatewayHoldBudgetMs, percentile(safe_ms, 50),
              percentile(safe_ms, 100), kGatewaySafeBudgetMs, percentile(stand_ms, 50), percentile(stand_ms, 100),
              kStandPoseBudgetMs);
  std::printf("  restart -> walking again: p50 %.0f ms, max %.0f ms; %d walk command(s) repeated after a hold; "
              "%d restart(s) not recovered within %lld s\n",
              percentile(recover_ms, 50), percentile(recover_ms, 100), retries_, not_recovered_,
              static_cast<long long>(recovery_limit().count()));
  RecordProperty("control_fault_p50_ms", std::to_string(percentile(fault_ms, 50)));
  RecordProperty("control_fault_max_ms", std::to_string(percentile(fault_ms, 100)));
  RecordProperty("gateway_hold_max_ms", std::to_string(percentile(hold_ms, 100)));
  RecordProperty("gateway_safe_max_ms", std::to_string(percentile(safe_ms, 100)));
}

}  // namespace
}  // namespace hexapod::system_test
