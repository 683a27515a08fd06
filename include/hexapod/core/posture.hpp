// Posture controllers of Section 3.3. The errors are e_x = x_i - x_r, e_y = y_i - y_r (ideal COG
// minus projected COG, {G}). Eqs. 13-14 give
//   delta_theta_x = K_p,x e_x + K_d,x de_x,   delta_theta_y = K_p,y e_y + K_d,y de_y
// with e in mm and de in mm/s. Two readings of delta_theta (PostureLaw):
//   kPositional  (the paper's): delta_theta is the compensation angle itself, in deg:
//                theta_c = delta_theta. Proportional only: a steady error remains.
//   kIntegrating delta_theta is a rate in deg/s integrated into theta_c, so the loop keeps
//                adjusting until the COG reaches the ideal COG (the guard of Fig. 20).
//   kIncremental delta_theta is the step of theta_c per control tick, in deg: the integrating
//                law with its gains times 1/period (50x at 20 ms), the paper read literally.
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "hexapod/core/model.hpp"

namespace hexapod {

enum class ControllerMode : std::uint8_t { kNone = 0, kLinearSmall = 1, kLinearLarge = 2, kFuzzy = 3, kLinearCustom = 4 };
const char* to_string(ControllerMode m);
// Parses none, linear-small, linear-large, fuzzy, linear (custom gains). False on anything else.
bool parse_controller(const char* text, ControllerMode& out);

const char* to_string(PostureLaw law);
// Parses integrating, positional. Returns false on anything else.
bool parse_posture_law(const char* text, PostureLaw& out);

// Units: deg (positional) or deg/s (integrating) per mm, and per (mm/s) for K_d.
struct PdGains {
  double K_p_x = 0.0, K_p_y = 0.0;
  double K_d_x = 0.0, K_d_y = 0.0;
};
inline constexpr PdGains kLinearSmallGains{0.2, 0.3, 0.05, 0.05};  // paper, Fig. 25
inline constexpr PdGains kLinearLargeGains{0.2, 0.5, 0.05, 0.05};  // paper, Fig. 26

// Fuzzy gain scheduling (Fig. 19): gains from the errors and their rates, in the units above.
class GainSchedule {
 public:
  virtual ~GainSchedule() = default;
  virtual PdGains gains(double e_x, double de_x, double e_y, double de_y) const noexcept = 0;
};

struct PostureOptions {
  double rate_filter_tau = 0.05;        // s, low-pass on de (IMU noise)
  double max_compensation = 0.35;       // rad, |theta_c| bound per axis
  PostureLaw law = PostureLaw::kIntegrating;
  bool law_override = false;            // true: law above, else the robot description's
  PdGains custom = kLinearSmallGains;   // gains of ControllerMode::kLinearCustom
};

class PostureController {
 public:
  PostureController(ControllerMode mode, const GainSchedule* fuzzy, PostureOptions options = {});

  // e in metres; active is false while set A supports (the controller holds theta_c).
  void update(const Eigen::Vector2d& e, double dt, bool active);
  void reset();
  void set_mode(ControllerMode mode) { mode_ = mode; }
  // Scales theta_c back (0..1) when the legs cannot realise all of it: no wind-up.
  void limit(double scale) { theta_c_ *= scale; }
  // The polygon e refers to has changed: its centroid jumped, the body did not move, so the next
  // derivative starts afresh instead of differentiating the jump.
  void restart_derivative() { have_prev_ = false; }
  void set_max_compensation(double rad) { options_.max_compensation = rad; }
  void set_law(PostureLaw law) { options_.law = law; }

  ControllerMode mode() const { return mode_; }
  PostureLaw law() const { return options_.law; }
  double theta_c_x() const { return theta_c_.x(); }  // rad, applied compensation
  double theta_c_y() const { return theta_c_.y(); }
  const Eigen::Vector2d& delta_theta() const { return delta_theta_; }  // deg or deg/s (law), Eqs. 13-14
  const Eigen::Vector2d& e_dot() const { return e_dot_; }              // m/s
  const PdGains& gains() const { return gains_; }

 private:
  ControllerMode mode_;
  const GainSchedule* fuzzy_;
  PostureOptions options_;
  PdGains gains_{};
  Eigen::Vector2d theta_c_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d delta_theta_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d e_prev_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d e_dot_ = Eigen::Vector2d::Zero();
  bool have_prev_ = false;
};

}  // namespace hexapod
