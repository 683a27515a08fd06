// Robot description: built once from config/robot.yaml, never changed afterwards.
// Symbols follow the paper (Section 3.2): leg i has D-H rows 1..4 (Eq. 1); row 1 is the fixed
// mount (theta_1 = mount angle, a_1 = L_1), rows 2..4 carry the joint variables theta_2..theta_4
// (coxa, femur, tibia). Link j of leg i has mass m_ij and COG offset bias_j (Eqs. 9-11).
#pragma once

#include <array>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace hexapod {

inline constexpr std::size_t kLegs = 6;
inline constexpr std::size_t kJointsPerLeg = 3;
inline constexpr std::size_t kJoints = kLegs * kJointsPerLeg;

enum class ServoType { RX28, RX64 };

// One row of the D-H table, Eq. 1. theta is theta_offset + q for a joint row.
struct DhRow {
  double theta_offset = 0.0;  // rad
  double d = 0.0;             // m
  double a = 0.0;             // m
  double alpha = 0.0;         // rad
};

struct JointSpec {
  std::string name;      // e.g. "FR2_femur": the JointState / JointCommand name
  double lower = 0.0;    // rad, limit on q
  double upper = 0.0;    // rad
  double max_velocity = 0.0;  // rad/s, servo no-load speed used by the rate limiter and the sim
  double max_torque = 0.0;    // N m, servo stall torque
  int servo_id = 0;      // Dynamixel ID on the bus
  ServoType servo = ServoType::RX28;
  int direction = 1;     // +1 or -1: servo angle = direction * q + zero_offset
  double zero_offset = 0.0;  // rad, servo angle (about its centre) at q = 0
  double mass = 0.0;     // kg, m_ij of the link this joint moves
  double bias = 0.0;     // m, bias_j of Eqs. 9-11
};

struct LegSpec {
  std::string name;                       // FL1 .. FR3
  std::array<DhRow, 4> dh;                // rows 1..4 of Table 2
  std::array<JointSpec, kJointsPerLeg> joints;
};

// Where each posture compensation of Section 3.3 goes: delta-theta is added to theta_3 and
// subtracted from theta_4 of the listed legs with the given sign (the tibia keeps its attitude).
struct CompensationTarget {
  std::size_t leg = 0;
  double sign = 1.0;
};

// How theta_c reaches the joints.
//   kLegAngles: the paper's literal mapping, theta_c added to theta_3 and subtracted from theta_4
//               of the comp_x / comp_y legs (tilts the body over its feet).
//   kBodyShift: the body moves over its feet by b = shift_per_rad * theta_c (x and y in {0}),
//               through the inverse kinematics of every leg: the COG moves 1:1 with b.
enum class CompensationMode { kLegAngles, kBodyShift };

// How Eqs. 13-14 give theta_c (posture.hpp): the angle itself (the paper's), its rate, or its
// step per control tick (the other literal reading of the paper).
enum class PostureLaw : std::uint8_t { kIntegrating = 0, kPositional = 1, kIncremental = 2 };

struct CompensationSpec {
  CompensationMode mode = CompensationMode::kBodyShift;
  PostureLaw law = PostureLaw::kIntegrating;
  double shift_per_rad = 0.065;  // m of body shift per rad of theta_c (the femur length)
  double max_angle = 0.35;       // rad, |theta_c| bound per axis
};

// What ripple and wave centre the COG on (the tripod always the polygon of the set it is about to
// stand on, as the paper does): the polygon of the feet down at the moment, or all six feet's.
enum class PeriodicTarget : std::uint8_t { kSupport, kStance };

struct GaitDefaults {
  double stance_height = 0.14;   // m, frame {0} above the foot plane
  double stance_radius = 0.13;   // m, foot distance from the body centre when standing
  double step_length = 0.04;     // m
  double step_height = 0.03;     // m
  double period = 1.6;           // s, one cycle (steps 2, 3, 4)
  double epsilon = 0.006;        // m, the guard region of Fig. 20
  double guard_timeout = 2.0;    // s
  PeriodicTarget periodic_target = PeriodicTarget::kSupport;
  double handover = 0.0;         // s, ripple and wave: both feet down when one lands and the next lifts
};

// The bound on the gateway's holds and the planned sit it escalates to (supervisor/gateway_core.hpp).
struct SafetySpec {
  double hold_limit = 10.0;  // s, longest hold with torque on
  double sit_speed = 0.02;   // m/s, the body's descent
  double sit_height = 0.04;  // m, chest centre above the feet's plane at the end of the sit
};

struct RobotModel {
  std::string source;  // file it was loaded from, for error messages
  std::array<LegSpec, kLegs> legs;
  double body_mass = 0.0;                 // kg, m_0
  std::array<std::size_t, 3> set_a{};     // tripod set A (indices into legs)
  std::array<std::size_t, 3> set_b{};
  std::vector<CompensationTarget> comp_x;  // receives delta-theta_x
  std::vector<CompensationTarget> comp_y;  // receives delta-theta_y
  CompensationSpec compensation;
  GaitDefaults gait;
  SafetySpec safety;

  const JointSpec& joint(std::size_t k) const { return legs[k / kJointsPerLeg].joints[k % kJointsPerLeg]; }
  double total_mass() const;
  // Joint names in the order used on every topic (leg-major, coxa/femur/tibia).
  std::vector<std::string> joint_names() const;
  // Index of a joint by name, or -1.
  int joint_index(const std::string& name) const;
  // Index of a leg by name, or -1.
  int leg_index(const std::string& name) const;
  bool in_set_a(std::size_t leg) const;
};

// A robot description that is missing a field or is inconsistent. what() names file and field.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

RobotModel load_robot_model(const std::string& path);
RobotModel parse_robot_model(const std::string& yaml_text, const std::string& source_name);
// Throws ModelError if masses are not positive, limits are not ordered, sets do not partition the legs...
void validate(const RobotModel& model);

}  // namespace hexapod
