// Fuzzy gain scheduler of the fuzzy PD posture controller (paper Sect. 3.3, Figs. 18-19,
// Remark 2). Per axis a in {x, y} the inputs are the COG error e_a (ideal COG minus projected
// COG in {G}, mm) and its rate de_a (mm/s); the outputs are the gains K_p,a [(deg/s)/mm] and
// K_d,a [(deg/s)/(mm/s)] of Eqs. 13-14,
//   delta_theta_a = K_p,a e_a + K_d,a de_a,
// which the caller (the posture controller) evaluates.
//
// The rule base is a fuzzylite FLL file (config/fuzzy_pd.fll) with input variables e_x de_x e_y
// de_y, output variables K_p_x K_d_x K_p_y K_d_y, and one or more rule blocks whose rules each
// stay within one axis. fuzzylite parses it once; the membership functions and rules are then
// copied into plain arrays and evaluated by our own Mamdani inference (min conjunction and
// implication, max aggregation, centroid defuzzification at the file's resolution), which
// reproduces fuzzylite's Engine::process() without touching the heap.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

namespace hexapod {

enum class Axis { x, y };

// A bad FLL file or string: the message names the source and the problem.
class FuzzyError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Gains {
  double K_p = 0.0;    // (deg/s) per mm
  double K_d = 0.0;    // (deg/s) per (mm/s)
  bool valid = false;  // false: NaN input or no rule fired; K_p = K_d = 0 then
};

struct AxisGains {
  Gains x;
  Gains y;
};

namespace detail {
struct FuzzyModel;
}

class FuzzyGainScheduler {
 public:
  // Both throw FuzzyError: file missing or unreadable, FLL malformed, a rule naming an unknown
  // variable or term, a missing or unexpected variable, or a feature outside the supported
  // subset (terms Triangle, Trapezoid, Ramp; Minimum conjunction and implication, General
  // activation, Maximum aggregation, Centroid defuzzifier; no hedges, 'or', lock-previous).
  static FuzzyGainScheduler from_file(const std::string& path);
  // source names the string in error messages.
  static FuzzyGainScheduler from_string(const std::string& fll,
                                        const std::string& source = "<string>");

  // Gains for one axis. Inputs outside a variable's range saturate at the range end when the
  // variable has lock-range: true (as config/fuzzy_pd.fll does). A NaN input (e or de) gives
  // {0, 0, valid = false}; fuzzylite instead drops the NaN proposition from each rule's
  // minimum, which would schedule gains from the other input alone. No rule firing gives the
  // output variables' default values (valid = false when a default is NaN).
  // Allocation-free, deterministic, safe to call from several threads.
  Gains evaluate(Axis axis, double e, double de) const noexcept;
  AxisGains evaluate(double e_x, double de_x, double e_y, double de_y) const noexcept;

  const std::string& source() const noexcept;

 private:
  explicit FuzzyGainScheduler(std::shared_ptr<const detail::FuzzyModel> model);
  std::shared_ptr<const detail::FuzzyModel> model_;  // immutable after load: cheap to copy
};

}  // namespace hexapod
