#include "hexapod/servo/config.hpp"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

namespace hexapod::servo {

namespace {

[[noreturn]] void fail(const std::string& source, const std::string& field, const std::string& what) {
  throw ConfigError(source + ": " + field + ": " + what);
}

template <typename T>
void read_register(const YAML::Node& n, const char* key, long max, T& out, const std::string& source,
                   const std::string& path) {
  const YAML::Node v = n[key];
  if (!v) return;
  long x = 0;
  if (!v.IsScalar() || !YAML::convert<long>::decode(v, x)) fail(source, path + "." + key, "expected a whole number");
  if (x < 0 || x > max) fail(source, path + "." + key, "must be 0.." + std::to_string(max));
  out = static_cast<T>(x);
}

void read_settings(const YAML::Node& n, ServoSettings& s, const std::string& source, const std::string& path) {
  if (!n.IsMap()) fail(source, path, "expected a mapping");
  static const std::set<std::string> known{"cw_compliance_margin", "ccw_compliance_margin", "cw_compliance_slope",
                                           "ccw_compliance_slope", "punch", "torque_limit", "backlash_deg",
                                           "alarm_led", "alarm_shutdown"};
  for (const auto& kv : n) {
    const std::string key = kv.first.as<std::string>();
    if (known.count(key) == 0) fail(source, path + "." + key, "unknown key");
  }
  ControlTable& t = s.table;
  read_register(n, "cw_compliance_margin", 254, t.cw_compliance_margin, source, path);
  read_register(n, "ccw_compliance_margin", 254, t.ccw_compliance_margin, source, path);
  read_register(n, "cw_compliance_slope", 254, t.cw_compliance_slope, source, path);
  read_register(n, "ccw_compliance_slope", 254, t.ccw_compliance_slope, source, path);
  read_register(n, "punch", kMaxRegister, t.punch, source, path);
  read_register(n, "torque_limit", kMaxRegister, t.torque_limit, source, path);
  read_register(n, "alarm_led", 127, s.alarm_led, source, path);  // the 7 error bits
  read_register(n, "alarm_shutdown", 127, s.alarm_shutdown, source, path);
  if (const YAML::Node b = n["backlash_deg"]) {
    double x = 0.0;
    if (!b.IsScalar() || !YAML::convert<double>::decode(b, x) || !std::isfinite(x) || x < 0.0 || x > 10.0)
      fail(source, path + ".backlash_deg", "expected a number in 0..10 deg");
    s.backlash_deg = x;
  }
  if (const char* why = check(t); *why != '\0') fail(source, path, why);
}

}  // namespace

void validate(const ServoControl& c) {
  for (const auto* s : {&c.rx28, &c.rx64}) {
    const char* name = s == &c.rx28 ? "RX-28" : "RX-64";
    if (const char* why = check(s->table); *why != '\0') throw ConfigError(std::string("servo_control.") + name + ": " + why);
    if (!(std::isfinite(s->backlash_deg) && s->backlash_deg >= 0.0))
      throw ConfigError(std::string("servo_control.") + name + ": backlash_deg must be >= 0");
  }
}

ServoControl parse_servo_control(const std::string& yaml_text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ": not valid YAML: " + e.what());
  }
  ServoControl c;
  if (!root.IsMap()) return c;
  const YAML::Node sc = root["servo_control"];
  if (!sc) return c;
  if (!sc.IsMap()) fail(source, "servo_control", "expected a mapping");
  for (const auto& kv : sc) {
    const std::string type = kv.first.as<std::string>();
    if (type == "RX-28") read_settings(kv.second, c.rx28, source, "servo_control.RX-28");
    else if (type == "RX-64") read_settings(kv.second, c.rx64, source, "servo_control.RX-64");
    else fail(source, "servo_control." + type, "unknown servo type (RX-28 or RX-64)");
  }
  return c;
}

ServoControl load_servo_control(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_servo_control(ss.str(), path);
}

}  // namespace hexapod::servo
