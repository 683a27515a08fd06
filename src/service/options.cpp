#include "hexapod/service/options.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "hexapod/core/paths.hpp"

namespace hexapod::service {

void add_common_options(CLI::App& app, CommonOptions& o) {
  app.add_option("--namespace", o.ros_namespace, "Robot namespace of the ROS topics (/NS/joint_states ...)")->capture_default_str();
  app.add_option("--qos", o.qos_file, "Fast DDS XML profile file [default: qos/hexapod_qos.xml]");
  app.add_option("--profile", o.participant_profile, "Participant profile in the QoS file")->capture_default_str();
  app.add_option("--robot", o.robot_file, "Robot description YAML [default: config/robot.yaml]");
  app.add_option("--duration", o.duration, "Run for S seconds, 0 = until SIGINT/SIGTERM")->capture_default_str();
  app.add_option("--period-ms", o.period_ms, "Control loop period in ms; QoS deadlines scale with it (profiles are written for 20 ms)")->capture_default_str();
  app.add_option("--log-level", o.log_level, "trace, debug, info, warn, error, off")->capture_default_str();
  app.add_option("--summary", o.summary_file, "Write a JSON summary of the run to this file on exit");
  app.add_option("--secure", o.secure_dir, "DDS-Security: directory made by scripts/make-certs.sh (docs/security.md)");
  app.add_option("--identity", o.identity, "DDS-Security: identity (certificate) in the --secure directory")->capture_default_str();
  app.footer("Environment: ROS_DOMAIN_ID selects the DDS domain (default 0).\n"
             "Exit codes: 0 ok, 1 failure or command rejected, 2 bad configuration, 3 hardware failure,\n"
             "4 timed out waiting for a peer, 64 bad command line.");
}

void add_stats_window_option(CLI::App& app, CommonOptions& o) {
  app.add_option("--stats-after", o.stats_after,
                 "Summary: also count deadline misses and lost commands from S seconds after start on (start-up and "
                 "discovery excluded), as \"window\"")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e6));
}

void finish_common_options(CommonOptions& o) {
  if (o.qos_file.empty()) o.qos_file = hexapod::data_path("qos/hexapod_qos.xml");
  if (o.robot_file.empty()) o.robot_file = hexapod::data_path("config/robot.yaml");
  if (!std::isfinite(o.duration) || o.duration < 0.0) throw CLI::ValidationError("--duration", "must be >= 0 s");
  if (!std::isfinite(o.period_ms) || o.period_ms < 0.5 || o.period_ms > 1000.0)
    throw CLI::ValidationError("--period-ms", "must be within [0.5, 1000] ms");
  const auto level = spdlog::level::from_str(o.log_level);
  if (level == spdlog::level::off && o.log_level != "off") throw CLI::ValidationError("--log-level", "unknown level '" + o.log_level + "'");
  // Logs go to stderr: stdout carries data (--json lines, verdicts) that tools parse.
  spdlog::set_default_logger(spdlog::stderr_color_mt("hexapod"));
  spdlog::set_level(level);
}

dds::ContextOptions context_options(const CommonOptions& c) {
  dds::ContextOptions o;
  o.qos_file = c.qos_file;
  o.participant_profile = c.participant_profile;
  o.deadline_scale = c.deadline_scale();
  o.ros_namespace = c.ros_namespace;
  // "r1/control pid 4242": what a gateway names when it sees two joint-command writers.
  std::string ns = c.ros_namespace;
  if (!ns.empty() && ns.front() == '/') ns.erase(0, 1);
  o.event_log = c.event_log;
  o.participant_name = (ns.empty() ? "" : ns + "/") + (c.identity.empty() ? "hexapod" : c.identity) + " pid " + std::to_string(::getpid());
  if (!c.secure_dir.empty()) o.security = dds::security_files(c.secure_dir, c.identity);
  return o;
}

void write_summary(const CommonOptions& o, const std::string& json) {
  if (o.summary_file.empty()) return;
  std::FILE* f = std::fopen(o.summary_file.c_str(), "w");
  if (f == nullptr) {
    spdlog::error("cannot write the summary to {}", o.summary_file);
    return;
  }
  std::fprintf(f, "%s\n", json.c_str());
  std::fclose(f);
}

int parse(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitUsage;
  }
  return -1;
}

}  // namespace hexapod::service
