// Options every executable shares, parsed with CLI11, and the exit codes they all use.
#pragma once

#include <chrono>
#include <string>

#include <CLI/CLI.hpp>

#include "hexapod/dds/context.hpp"
#include "hexapod/supervisor/sensor_watch.hpp"

namespace hexapod::service {

// Exit codes of every tool (also in docs/usage.md): 0 done, 1 runtime failure or command rejected,
// 2 bad configuration (robot, QoS or rule file), 3 hardware failure, 4 timed out waiting for a
// peer, 64 bad command line, 130 interrupted.
// Plain ints in a namespace of their own: main() returns them.
namespace exit_codes {
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitConfig = 2;
inline constexpr int kExitHardware = 3;
inline constexpr int kExitTimeout = 4;
inline constexpr int kExitUsage = 64;
inline constexpr int kExitInterrupted = 130;  // SIGINT/SIGTERM before the work was done
}  // namespace exit_codes
using exit_codes::kExitConfig;  // the services' own code says them unqualified
using exit_codes::kExitFailure;
using exit_codes::kExitHardware;
using exit_codes::kExitInterrupted;
using exit_codes::kExitOk;
using exit_codes::kExitTimeout;
using exit_codes::kExitUsage;

using supervisor::kMissedPeriods;  // the services' watchdogs (supervisor/sensor_watch.hpp)

struct CommonOptions {
  std::string ros_namespace = "hexapod";
  std::string qos_file;             // default: the installed / source-tree qos/hexapod_qos.xml
  std::string participant_profile = "hexapod_participant";
  std::string robot_file;           // default: config/robot.yaml
  double duration = 0.0;            // s, 0 = until SIGINT/SIGTERM
  double period_ms = 20.0;          // loop period; deadlines scale with period_ms / 20
  std::string log_level = "info";
  std::string summary_file;         // JSON summary written on exit (for benchmarks and tests)
  double stats_after = 0.0;         // s; > 0: the summary also counts misses from then on ("window")
  std::string secure_dir;           // DDS-Security files (scripts/make-certs.sh); empty: off
  std::string identity;             // certificate in secure_dir; each main sets its role first
  dds::EventLog* event_log = nullptr;  // timing events (--event-log of the services), owned by main

  std::chrono::nanoseconds period() const {
    return std::chrono::nanoseconds(static_cast<long long>(period_ms * 1e6));
  }
  double deadline_scale() const { return period_ms / 20.0; }
};

// Adds --namespace --qos --profile --robot --duration --period-ms --log-level --summary --secure
// --identity.
void add_common_options(CLI::App& app, CommonOptions& o);
// Adds --stats-after (the services' summaries: a steady-state window after start-up).
void add_stats_window_option(CLI::App& app, CommonOptions& o);
// Fills defaults, validates, applies the log level. Throws CLI::ValidationError on bad values.
void finish_common_options(CommonOptions& o);

// The DDS context every executable builds from the common options.
dds::ContextOptions context_options(const CommonOptions& o);

// Writes a JSON text to o.summary_file if one was given (errors logged, not thrown).
void write_summary(const CommonOptions& o, const std::string& json);

// Runs CLI11 parsing: returns -1 to go on, or the exit code to return (0 for --help).
int parse(CLI::App& app, int argc, char** argv);

}  // namespace hexapod::service
