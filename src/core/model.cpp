#include "hexapod/core/model.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "hexapod/core/units.hpp"

namespace hexapod {
namespace {

constexpr double kDeg = kDegToRad;
constexpr const char* kJointTypes[kJointsPerLeg] = {"coxa", "femur", "tibia"};

// Reads a required scalar; every failure names the file and the field path.
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw ModelError(source_ + ": " + field + ": " + what);
  }

  YAML::Node child(const YAML::Node& n, const std::string& key, const std::string& path) const {
    if (!n.IsMap()) fail(path, "expected a mapping");
    YAML::Node c = n[key];
    if (!c) fail(path.empty() ? key : path + "." + key, "missing");
    return c;
  }

  double number(const YAML::Node& n, const std::string& key, const std::string& path) const {
    const std::string field = path.empty() ? key : path + "." + key;
    YAML::Node c = child(n, key, path);
    double v = 0.0;
    if (!c.IsScalar() || !YAML::convert<double>::decode(c, v)) fail(field, "expected a number");
    if (!std::isfinite(v)) fail(field, "must be finite");
    return v;
  }

  std::string text(const YAML::Node& n, const std::string& key, const std::string& path) const {
    YAML::Node c = child(n, key, path);
    if (!c.IsScalar()) fail(path.empty() ? key : path + "." + key, "expected a string");
    return c.as<std::string>();
  }

  YAML::Node sequence(const YAML::Node& n, const std::string& key, const std::string& path,
                      std::size_t size) const {
    const std::string field = path.empty() ? key : path + "." + key;
    YAML::Node c = child(n, key, path);
    if (!c.IsSequence()) fail(field, "expected a list");
    if (size != 0 && c.size() != size) fail(field, "expected " + std::to_string(size) + " entries, got " + std::to_string(c.size()));
    return c;
  }

  double element(const YAML::Node& seq, std::size_t i, const std::string& field) const {
    double v = 0.0;
    if (!seq[i].IsScalar() || !YAML::convert<double>::decode(seq[i], v) || !std::isfinite(v))
      fail(field + "[" + std::to_string(i) + "]", "expected a finite number");
    return v;
  }

 private:
  std::string source_;
};

ServoType servo_type(const Reader& r, const std::string& s, const std::string& field) {
  if (s == "RX-28") return ServoType::RX28;
  if (s == "RX-64") return ServoType::RX64;
  r.fail(field, "unknown servo '" + s + "' (RX-28 or RX-64)");
}

std::size_t leg_by_name(const Reader& r, const RobotModel& m, const std::string& name, const std::string& field) {
  const int i = m.leg_index(name);
  if (i < 0) r.fail(field, "unknown leg '" + name + "'");
  return static_cast<std::size_t>(i);
}

std::array<std::size_t, 3> tripod_set(const Reader& r, const RobotModel& m, const YAML::Node& root, const std::string& key) {
  const YAML::Node seq = r.sequence(r.child(root, "tripod", ""), key, "tripod", 3);
  std::array<std::size_t, 3> out{};
  for (std::size_t i = 0; i < 3; ++i)
    out[i] = leg_by_name(r, m, seq[i].as<std::string>(), "tripod." + key);
  return out;
}

std::vector<CompensationTarget> compensation(const Reader& r, const RobotModel& m, const YAML::Node& root, const std::string& axis) {
  const std::string path = "compensation." + axis;
  const YAML::Node seq = r.sequence(r.child(root, "compensation", ""), axis, "compensation", 0);
  std::vector<CompensationTarget> out;
  for (std::size_t i = 0; i < seq.size(); ++i) {
    const std::string p = path + "[" + std::to_string(i) + "]";
    CompensationTarget t;
    t.leg = leg_by_name(r, m, r.text(seq[i], "leg", p), p + ".leg");
    t.sign = r.number(seq[i], "sign", p);
    if (t.sign != 1.0 && t.sign != -1.0) r.fail(p + ".sign", "must be 1 or -1");
    out.push_back(t);
  }
  return out;
}

}  // namespace

double RobotModel::total_mass() const {
  double m = body_mass;
  for (const auto& leg : legs)
    for (const auto& j : leg.joints) m += j.mass;
  return m;
}

std::vector<std::string> RobotModel::joint_names() const {
  std::vector<std::string> names;
  names.reserve(kJoints);
  for (const auto& leg : legs)
    for (const auto& j : leg.joints) names.push_back(j.name);
  return names;
}

int RobotModel::joint_index(const std::string& name) const {
  for (std::size_t k = 0; k < kJoints; ++k)
    if (joint(k).name == name) return static_cast<int>(k);
  return -1;
}

int RobotModel::leg_index(const std::string& name) const {
  for (std::size_t i = 0; i < kLegs; ++i)
    if (legs[i].name == name) return static_cast<int>(i);
  return -1;
}

bool RobotModel::in_set_a(std::size_t leg) const {
  return std::find(set_a.begin(), set_a.end(), leg) != set_a.end();
}

RobotModel parse_robot_model(const std::string& yaml_text, const std::string& source) {
  Reader r(source);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ModelError(source + ": not valid YAML: " + e.what());
  }
  if (!root.IsMap()) r.fail("(top level)", "expected a mapping");

  RobotModel m;
  m.source = source;
  m.body_mass = r.number(root, "body_mass", "");

  const YAML::Node dh = r.sequence(root, "dh", "", kJointsPerLeg);
  const YAML::Node joints = r.child(root, "joints", "");
  const YAML::Node servos = r.child(root, "servos", "");
  const YAML::Node legs = r.sequence(root, "legs", "", kLegs);

  for (std::size_t i = 0; i < kLegs; ++i) {
    const std::string lp = "legs[" + std::to_string(i) + "]";
    const YAML::Node ln = legs[i];
    LegSpec& leg = m.legs[i];
    leg.name = r.text(ln, "name", lp);
    leg.dh[0] = DhRow{r.number(ln, "mount_angle_deg", lp) * kDeg, 0.0, r.number(ln, "mount_radius", lp), 0.0};
    const YAML::Node ids = r.sequence(ln, "servo_ids", lp, kJointsPerLeg);
    const YAML::Node dir = r.sequence(ln, "direction", lp, kJointsPerLeg);
    const YAML::Node zero = r.sequence(ln, "zero_offset_deg", lp, kJointsPerLeg);
    for (std::size_t j = 0; j < kJointsPerLeg; ++j) {
      const std::string dp = "dh[" + std::to_string(j) + "]";
      if (r.text(dh[j], "joint", dp) != kJointTypes[j])
        r.fail(dp + ".joint", std::string("expected '") + kJointTypes[j] + "'");
      leg.dh[j + 1] = DhRow{r.number(dh[j], "theta_offset_deg", dp) * kDeg, r.number(dh[j], "d", dp),
                            r.number(dh[j], "a", dp), r.number(dh[j], "alpha_deg", dp) * kDeg};
      const std::string jp = std::string("joints.") + kJointTypes[j];
      const YAML::Node jn = r.child(joints, kJointTypes[j], "joints");
      JointSpec& js = leg.joints[j];
      js.name = leg.name + "_" + kJointTypes[j];
      js.lower = r.number(jn, "lower_deg", jp) * kDeg;
      js.upper = r.number(jn, "upper_deg", jp) * kDeg;
      const std::string servo = r.text(jn, "servo", jp);
      js.servo = servo_type(r, servo, jp + ".servo");
      const YAML::Node sn = r.child(servos, servo, "servos");
      js.max_torque = r.number(sn, "max_torque", "servos." + servo);
      js.max_velocity = r.number(sn, "max_velocity_deg_s", "servos." + servo) * kDeg;
      js.mass = r.number(jn, "mass", jp);
      js.bias = r.number(jn, "bias", jp);
      js.servo_id = static_cast<int>(r.element(ids, j, lp + ".servo_ids"));
      js.direction = static_cast<int>(r.element(dir, j, lp + ".direction"));
      js.zero_offset = r.element(zero, j, lp + ".zero_offset_deg") * kDeg;
    }
  }
  m.set_a = tripod_set(r, m, root, "set_a");
  m.set_b = tripod_set(r, m, root, "set_b");
  m.comp_x = compensation(r, m, root, "x");
  m.comp_y = compensation(r, m, root, "y");
  const YAML::Node cn = r.child(root, "compensation", "");
  const std::string mode = r.text(cn, "mode", "compensation");
  if (mode == "body_shift") m.compensation.mode = CompensationMode::kBodyShift;
  else if (mode == "leg_angles") m.compensation.mode = CompensationMode::kLegAngles;
  else r.fail("compensation.mode", "unknown mode '" + mode + "' (body_shift or leg_angles)");
  const std::string law = cn["law"] ? r.text(cn, "law", "compensation") : std::string("integrating");
  if (law == "integrating") m.compensation.law = PostureLaw::kIntegrating;
  else if (law == "positional") m.compensation.law = PostureLaw::kPositional;
  else if (law == "incremental") m.compensation.law = PostureLaw::kIncremental;
  else r.fail("compensation.law", "unknown law '" + law + "' (integrating, positional or incremental)");
  m.compensation.shift_per_rad = r.number(cn, "shift_per_rad", "compensation");
  m.compensation.max_angle = r.number(cn, "max_deg", "compensation") * kDeg;

  const YAML::Node g = r.child(root, "gait", "");
  m.gait.stance_height = r.number(g, "stance_height", "gait");
  m.gait.stance_radius = r.number(g, "stance_radius", "gait");
  m.gait.step_length = r.number(g, "step_length", "gait");
  m.gait.step_height = r.number(g, "step_height", "gait");
  m.gait.period = r.number(g, "period", "gait");
  m.gait.epsilon = r.number(g, "epsilon", "gait");
  m.gait.guard_timeout = r.number(g, "guard_timeout", "gait");
  m.gait.handover = g["handover"] ? r.number(g, "handover", "gait") : 0.0;
  const std::string target = g["periodic_target"] ? r.text(g, "periodic_target", "gait") : std::string("support");
  if (target == "support") m.gait.periodic_target = PeriodicTarget::kSupport;
  else if (target == "stance") m.gait.periodic_target = PeriodicTarget::kStance;
  else r.fail("gait.periodic_target", "unknown target '" + target + "' (support or stance)");
  if (const YAML::Node sn = root["safety"]) {  // optional: the defaults of SafetySpec
    if (sn["hold_limit"]) m.safety.hold_limit = r.number(sn, "hold_limit", "safety");
    if (sn["sit_speed"]) m.safety.sit_speed = r.number(sn, "sit_speed", "safety");
    if (sn["sit_height"]) m.safety.sit_height = r.number(sn, "sit_height", "safety");
  }
  validate(m);
  return m;
}

RobotModel load_robot_model(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ModelError(path + ": cannot open robot description (pass --robot FILE)");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_robot_model(ss.str(), path);
}

void validate(const RobotModel& m) {
  auto fail = [&](const std::string& field, const std::string& what) {
    throw ModelError(m.source + ": " + field + ": " + what);
  };
  if (!(m.body_mass > 0.0)) fail("body_mass", "must be positive");
  std::set<std::string> names;
  std::set<int> ids;
  for (const auto& leg : m.legs) {
    if (!names.insert(leg.name).second) fail("legs", "duplicate leg name '" + leg.name + "'");
    for (const auto& j : leg.joints) {
      if (!(j.mass > 0.0)) fail(j.name + ".mass", "must be positive");
      if (!(j.bias >= 0.0)) fail(j.name + ".bias", "must not be negative");
      if (!(j.lower < j.upper)) fail(j.name + " limits", "lower must be below upper");
      if (j.lower < -150.0 * kDeg - 1e-9 || j.upper > 150.0 * kDeg + 1e-9)
        fail(j.name + " limits", "outside the servo's 300 deg range (+-150 deg)");
      if (!(j.max_torque > 0.0) || !(j.max_velocity > 0.0)) fail(j.name, "servo torque and speed must be positive");
      if (j.direction != 1 && j.direction != -1) fail(j.name + ".direction", "must be 1 or -1");
      if (j.servo_id < 0 || j.servo_id > 253) fail(j.name + ".servo_id", "must be 0..253");
      if (!ids.insert(j.servo_id).second) fail(j.name + ".servo_id", "duplicate servo id " + std::to_string(j.servo_id));
    }
  }
  std::set<std::size_t> a(m.set_a.begin(), m.set_a.end()), b(m.set_b.begin(), m.set_b.end());
  std::set<std::size_t> all(a);
  all.insert(b.begin(), b.end());
  if (a.size() != 3 || b.size() != 3 || all.size() != kLegs) fail("tripod", "set_a and set_b must partition the six legs");
  for (const auto* comp : {&m.comp_x, &m.comp_y})
    for (const auto& t : *comp)
      if (m.in_set_a(t.leg)) fail("compensation", "leg " + m.legs[t.leg].name + " is not in set B (the controller runs while set B supports)");
  for (const auto& leg : m.legs) {  // the structure leg_inverse() solves in closed form
    const auto& d = leg.dh;
    const bool coxa_vertical = std::abs(d[0].alpha) < 1e-9;
    const bool femur_horizontal = std::abs(std::abs(d[1].alpha) - M_PI / 2) < 1e-9;
    const bool planar = std::abs(d[2].alpha) < 1e-9 && std::abs(d[3].alpha) < 1e-9;
    const bool no_offsets = d[1].d == 0.0 && d[2].d == 0.0 && d[3].d == 0.0;
    if (!coxa_vertical || !femur_horizontal || !planar || !no_offsets)
      fail("dh", "expected a coxa-femur-tibia leg (alpha = 0, +-90, 0, 0 deg; d = 0)");
    if (!(d[1].a > 0.0 && d[2].a > 0.0 && d[3].a > 0.0)) fail("dh", "link lengths a must be positive");
  }
  if (!(m.compensation.shift_per_rad > 0.0)) fail("compensation.shift_per_rad", "must be positive");
  if (!(m.compensation.max_angle > 0.0)) fail("compensation.max_deg", "must be positive");
  const GaitDefaults& g = m.gait;
  if (!(g.stance_height > 0.0)) fail("gait.stance_height", "must be positive");
  if (!(g.stance_radius > 0.0)) fail("gait.stance_radius", "must be positive");
  if (!(g.step_length >= 0.0)) fail("gait.step_length", "must not be negative");
  if (!(g.step_height >= 0.0)) fail("gait.step_height", "must not be negative");
  if (!(g.period > 0.0)) fail("gait.period", "must be positive");
  if (!(g.epsilon > 0.0)) fail("gait.epsilon", "must be positive");
  if (!(g.guard_timeout > 0.0)) fail("gait.guard_timeout", "must be positive");
  if (!(g.handover >= 0.0 && g.handover <= 0.2)) fail("gait.handover", "must be in [0, 0.2] s");
  const SafetySpec& sp = m.safety;
  if (!(sp.hold_limit > 0.0 && sp.hold_limit <= 600.0)) fail("safety.hold_limit", "must be in (0, 600] s");
  if (!(sp.sit_speed > 0.0 && sp.sit_speed <= 0.2)) fail("safety.sit_speed", "must be in (0, 0.2] m/s");
  if (!(sp.sit_height > 0.0 && sp.sit_height < g.stance_height))
    fail("safety.sit_height", "must be positive and below gait.stance_height");
}

}  // namespace hexapod
