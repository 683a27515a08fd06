#include "hexapod/core/posture.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "hexapod/core/units.hpp"

namespace hexapod {

const char* to_string(ControllerMode m) {
  switch (m) {
    case ControllerMode::kNone: return "none";
    case ControllerMode::kLinearSmall: return "linear-small";
    case ControllerMode::kLinearLarge: return "linear-large";
    case ControllerMode::kFuzzy: return "fuzzy";
    case ControllerMode::kLinearCustom: return "linear";
  }
  return "unknown";
}

const char* to_string(PostureLaw law) {
  switch (law) {
    case PostureLaw::kIntegrating: return "integrating";
    case PostureLaw::kPositional: return "positional";
    case PostureLaw::kIncremental: return "incremental";
  }
  return "unknown";
}

bool parse_posture_law(const char* text, PostureLaw& out) {
  for (PostureLaw l : {PostureLaw::kIntegrating, PostureLaw::kPositional, PostureLaw::kIncremental}) {
    if (std::strcmp(text, to_string(l)) == 0) {
      out = l;
      return true;
    }
  }
  return false;
}

bool parse_controller(const char* text, ControllerMode& out) {
  for (ControllerMode m : {ControllerMode::kNone, ControllerMode::kLinearSmall, ControllerMode::kLinearLarge,
                           ControllerMode::kFuzzy, ControllerMode::kLinearCustom}) {
    if (std::strcmp(text, to_string(m)) == 0) {
      out = m;
      return true;
    }
  }
  return false;
}

PostureController::PostureController(ControllerMode mode, const GainSchedule* fuzzy, PostureOptions options)
    : mode_(mode), fuzzy_(fuzzy), options_(options) {}

void PostureController::reset() {
  theta_c_.setZero();
  delta_theta_.setZero();
  e_dot_.setZero();
  have_prev_ = false;
}

void PostureController::update(const Eigen::Vector2d& e, double dt, bool active) {
  if (!active || mode_ == ControllerMode::kNone || !(dt > 0.0) || !e.allFinite()) {
    have_prev_ = false;  // a fresh derivative when the controller comes back on
    delta_theta_.setZero();
    return;
  }
  if (have_prev_) {
    const double a = dt / (options_.rate_filter_tau + dt);
    e_dot_ += a * ((e - e_prev_) / dt - e_dot_);
  } else {
    e_dot_.setZero();
  }
  e_prev_ = e;
  have_prev_ = true;

  const Eigen::Vector2d e_mm = 1e3 * e, de_mm = 1e3 * e_dot_;
  switch (mode_) {
    case ControllerMode::kLinearSmall: gains_ = kLinearSmallGains; break;
    case ControllerMode::kLinearLarge: gains_ = kLinearLargeGains; break;
    case ControllerMode::kLinearCustom: gains_ = options_.custom; break;
    case ControllerMode::kFuzzy:
      gains_ = fuzzy_ != nullptr ? fuzzy_->gains(e_mm.x(), de_mm.x(), e_mm.y(), de_mm.y()) : PdGains{};
      break;
    case ControllerMode::kNone: break;
  }
  // Eqs. 13-14: the angle itself (deg), or its rate (deg/s) integrated into theta_c (rad).
  delta_theta_.x() = gains_.K_p_x * e_mm.x() + gains_.K_d_x * de_mm.x();
  delta_theta_.y() = gains_.K_p_y * e_mm.y() + gains_.K_d_y * de_mm.y();
  if (!delta_theta_.allFinite()) delta_theta_.setZero();
  const double lim = options_.max_compensation;
  Eigen::Vector2d next = theta_c_;
  switch (options_.law) {
    case PostureLaw::kPositional: next = delta_theta_ * kDegToRad; break;
    case PostureLaw::kIncremental: next = theta_c_ + delta_theta_ * kDegToRad; break;  // per tick, whatever dt
    case PostureLaw::kIntegrating: next = theta_c_ + delta_theta_ * kDegToRad * dt; break;
  }
  theta_c_ = next.cwiseMax(-lim).cwiseMin(lim);
}

}  // namespace hexapod
