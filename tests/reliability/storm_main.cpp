// hexapod_storm: a command storm from a process of its own. Publishes N GaitCommands, a seeded mix
// of valid walks and hostile ones (NaN, infinity, huge or negative values, periods out of range,
// unknown command and controller enums), plus RELAX commands on a wrong namespace that must have no
// effect. Every command on the robot's namespace is delivered (KEEP_ALL writer and reader, reliable
// flow control); the verdicts seen in GaitState are checked against the kind sent. --summary
// writes what was sent per kind, for the test to compare with the control service's counts.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <random>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "hexapod/dds/context.hpp"
#include "hexapod/dds/ros_time.hpp"
#include "hexapod/service/options.hpp"

namespace {

using Clock = std::chrono::steady_clock;
namespace hd = hexapod::dds;
using hexapod_msgs::msg::GaitCommand;

enum class Kind { kValid, kNan, kInf, kHugeLength, kNegativeLength, kHugeHeight, kBadPeriod, kUnknownCommand, kUnknownController };
constexpr const char* kKindNames[] = {"valid", "nan", "inf", "huge_length", "negative_length", "huge_height",
                                      "bad_period", "unknown_command", "unknown_controller"};
constexpr int kKinds = 9;

// A command of the given kind. Valid ones are walks inside every bound (so the robot keeps walking).
GaitCommand make(Kind kind, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_int_distribution<int> pick(0, 2);
  GaitCommand c;
  c.header().stamp(hd::ros_now());
  c.command(1);  // WALK
  c.lease_duration(5.0);  // the longest: the robot still walks on the storm's last valid WALK when the test looks
  c.controller(static_cast<std::uint8_t>(std::uniform_int_distribution<int>(0, 3)(rng)));
  c.step_length(0.01 + 0.04 * u(rng));
  c.step_height(0.015 + 0.015 * u(rng));
  c.period(1.2 + 0.8 * u(rng));
  const double big = std::pow(10.0, 3.0 + 300.0 * u(rng));
  auto set_one = [&](double v) {
    switch (pick(rng)) {
      case 0: c.step_length(v); break;
      case 1: c.step_height(v); break;
      default: c.period(v); break;
    }
  };
  switch (kind) {
    case Kind::kValid: break;
    case Kind::kNan: set_one(std::numeric_limits<double>::quiet_NaN()); break;
    case Kind::kInf: set_one(u(rng) < 0.5 ? std::numeric_limits<double>::infinity() : -std::numeric_limits<double>::infinity()); break;
    case Kind::kHugeLength: c.step_length(big); break;
    case Kind::kNegativeLength: c.step_length(-big); break;
    case Kind::kHugeHeight: c.step_height(big); break;
    case Kind::kBadPeriod: c.period(u(rng) < 0.5 ? big : 0.0); break;
    case Kind::kUnknownCommand: c.command(  /* 4 is RENEW */ static_cast<std::uint8_t>(std::uniform_int_distribution<int>(5, 255)(rng))); break;
    case Kind::kUnknownController: c.controller(static_cast<std::uint8_t>(std::uniform_int_distribution<int>(4, 255)(rng))); break;
  }
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  using hexapod::service::CommonOptions;
  using hexapod::service::kExitConfig;
  using hexapod::service::kExitFailure;
  using hexapod::service::kExitOk;
  using hexapod::service::kExitTimeout;
  CLI::App app{"hexapod_storm: publishes a seeded storm of valid and hostile GaitCommands (tests/reliability)."};
  CommonOptions common;
  common.identity = "operator";
  std::uint64_t count = 100000, seed = 1;
  std::string wrong_ns = "intruder";
  double wrong_share = 0.05, valid_share = 0.3, timeout = 120.0, rate = 0.0;
  hexapod::service::add_common_options(app, common);
  app.add_option("--count", count, "Commands on the robot's namespace")->capture_default_str();
  app.add_option("--seed", seed, "Seed of the mix")->capture_default_str();
  app.add_option("--wrong-namespace", wrong_ns, "Namespace of the commands that must have no effect")->capture_default_str();
  app.add_option("--wrong-share", wrong_share, "Extra RELAX commands on the wrong namespace, per command")->capture_default_str()->check(CLI::Range(0.0, 1.0));
  app.add_option("--valid-share", valid_share, "Share of valid walks")->capture_default_str()->check(CLI::Range(0.0, 1.0));
  app.add_option("--rate", rate, "Commands per second, 0: as fast as reliable delivery allows")->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_option("--timeout", timeout, "Seconds for the whole storm")->capture_default_str();
  if (const int rc = hexapod::service::parse(app, argc, argv); rc >= 0) return rc;
  try {
    hexapod::service::finish_common_options(common);
    hd::Context ctx(hexapod::service::context_options(common));
    auto writer = ctx.create_writer<GaitCommand>(hd::topics::kGaitCommand, hd::profiles::kGaitCommandQueueWriter);
    auto wrong = ctx.create_writer<GaitCommand>("/" + wrong_ns + "/gait_command", hd::profiles::kGaitCommand.writer);
    auto verdicts = ctx.create_reader<hexapod_msgs::msg::GaitState>(hd::topics::kGaitState, hd::profiles::kState.reader);
    const auto t_end = Clock::now() + std::chrono::duration<double>(timeout);
    if (!writer.wait_for_readers(1, std::chrono::seconds(20))) {
      std::fprintf(stderr, "hexapod_storm: no control service on /%s\n", common.ros_namespace.c_str());
      return kExitTimeout;
    }
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::uniform_int_distribution<int> hostile(1, kKinds - 1);
    std::vector<std::uint8_t> kind_of(count + 1);  // by command id
    std::uint64_t sent[kKinds] = {}, retries = 0, wrong_sent = 0, checked = 0, wrong_verdicts = 0;
    std::uint32_t last_seen = 0;
    hexapod_msgs::msg::GaitState st;
    auto check_verdicts = [&] {
      while (verdicts.take_latest(st)) {
        const std::uint32_t id = st.last_command_id();
        if (id == 0 || id > count || id == last_seen) continue;  // hexapod_cmd's or already checked
        last_seen = id;
        ++checked;
        const bool valid = kind_of[id] == static_cast<std::uint8_t>(Kind::kValid);
        if (valid != st.last_command_accepted() || (!valid && st.reason().empty())) {
          ++wrong_verdicts;
          std::fprintf(stderr, "hexapod_storm: command %u (%s): accepted %d, reason '%s'\n", id, kKindNames[kind_of[id]],
                       st.last_command_accepted() ? 1 : 0, st.reason().c_str());
        }
      }
    };
    const auto t0 = Clock::now();
    for (std::uint64_t id = 1; id <= count; ++id) {
      if (rate > 0.0 && id % 8 == 0) std::this_thread::sleep_until(t0 + std::chrono::duration<double>(static_cast<double>(id) / rate));
      // The last one is valid: the robot is still walking after the storm.
      const Kind k = id == count || u(rng) < valid_share ? Kind::kValid : static_cast<Kind>(hostile(rng));
      GaitCommand c = make(k, rng);
      c.command_id(static_cast<std::uint32_t>(id));
      kind_of[id] = static_cast<std::uint8_t>(k);
      while (!writer.write(c)) {  // history full for max_blocking_time: the control is behind
        ++retries;
        if (Clock::now() > t_end) {
          std::fprintf(stderr, "hexapod_storm: timed out at command %llu\n", static_cast<unsigned long long>(id));
          return kExitTimeout;
        }
      }
      ++sent[static_cast<int>(k)];
      if (u(rng) < wrong_share) {
        GaitCommand r = make(Kind::kValid, rng);
        r.command(3);  // RELAX: would drop the robot if it leaked
        r.command_id(static_cast<std::uint32_t>(count + 1 + wrong_sent));
        wrong.write(r);
        ++wrong_sent;
      }
      if (id % 64 == 0) check_verdicts();
    }
    const double send_s = std::chrono::duration<double>(Clock::now() - t0).count();
    const bool acked = writer.entity()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(20, 0)) ==
                       eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
    while (last_seen != count && Clock::now() < t_end) {  // the verdict of the last command
      check_verdicts();
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    const double total_s = std::chrono::duration<double>(Clock::now() - t0).count();
    nlohmann::json by_kind;
    for (int k = 0; k < kKinds; ++k) by_kind[kKindNames[k]] = sent[k];
    const nlohmann::json j = {{"sent", count}, {"sent_by_kind", by_kind}, {"wrong_namespace_sent", wrong_sent},
                              {"write_retries", retries}, {"send_s", send_s}, {"rate", rate}, {"total_s", total_s},
                              {"acknowledged", acked}, {"verdicts_checked", checked}, {"verdicts_wrong", wrong_verdicts},
                              {"last_verdict_seen", last_seen == count}};
    hexapod::service::write_summary(common, j.dump());
    std::printf("%s\n", j.dump().c_str());
    return acked && last_seen == count && wrong_verdicts == 0 ? kExitOk : kExitFailure;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hexapod_storm: %s\n", e.what());
    return kExitConfig;
  }
}
