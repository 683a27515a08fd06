// Mamdani inference over the extracted arrays, step for step as fuzzylite 6.0 does it
// (General activation, Rule::activateWith/trigger, Aggregated::membership, Centroid), so the
// results agree with Engine::process(); only the sampling of the consequent terms is hoisted
// to load time.
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "fuzzy_model.hpp"
#include "hexapod/fuzzy/gain_scheduler.hpp"

namespace hexapod {
namespace {

using detail::AxisModel;
using detail::kMaxTerms;

// fl::Op::bound, as fl::Variable::setValue applies it with lock-range.
double bound(double x, double lo, double hi) noexcept {
  if (x > hi) return hi;
  if (x < lo) return lo;
  return x;
}

double defuzzify(const detail::OutputModel& out, const double* degree, const bool* fired_term,
                 bool fired) noexcept {
  if (!fired) return out.default_value;  // OutputVariable::defuzzify with an empty fuzzy output
  const std::size_t n = out.x.size();
  // Aggregated::membership: max over the triggered terms of min(mu_term(x), degree). A term
  // triggered by several rules counts once, at its highest degree: min and max are exact, so
  // max_r min(mu, d_r) == min(mu, max_r d_r).
  std::size_t active[kMaxTerms];
  std::size_t active_count = 0;
  for (std::size_t t = 0; t < out.terms; ++t) {
    if (fired_term[t]) active[active_count++] = t;
  }
  double area = 0.0, xcentroid = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    double y = 0.0;
    for (std::size_t k = 0; k < active_count; ++k) {
      const std::size_t t = active[k];
      const double mu = out.mu[t * n + i];
      const double clipped = mu < degree[t] ? mu : degree[t];  // fl::Op::min
      y = y > clipped ? y : clipped;                           // fl::Op::max
    }
    xcentroid += y * out.x[i];
    area += y;
  }
  const double value = xcentroid / area;  // NaN when all the mass lies outside the range
  return out.lock_range ? bound(value, out.minimum, out.maximum) : value;
}

Gains evaluate_axis(const AxisModel& m, double eps, double e, double de) noexcept {
  if (std::isnan(e) || std::isnan(de)) return {};
  const double input[2] = {e, de};
  double mu[2][kMaxTerms];
  for (std::size_t k = 0; k < 2; ++k) {
    const detail::InputModel& in = m.input[k];
    const double v = in.lock_range ? bound(input[k], in.minimum, in.maximum) : input[k];
    for (std::size_t t = 0; t < in.terms.size(); ++t) mu[k][t] = detail::membership(in.terms[t], v, eps);
  }

  double degree[2][kMaxTerms] = {};
  bool fired_term[2][kMaxTerms] = {};
  bool fired[2] = {false, false};
  for (const detail::RuleModel& rule : m.rules) {
    const detail::Proposition* p = &m.propositions[rule.first_proposition];
    double antecedent = mu[p[0].input][p[0].term];
    for (std::uint32_t j = 1; j < rule.propositions; ++j) {
      const double v = mu[p[j].input][p[j].term];
      antecedent = antecedent < v ? antecedent : v;  // Minimum conjunction
    }
    const double activation = rule.weight * antecedent;
    if (!detail::is_gt(activation, 0.0, eps)) continue;  // Rule::trigger's threshold
    const detail::Conclusion* c = &m.conclusions[rule.first_conclusion];
    for (std::uint32_t j = 0; j < rule.conclusions; ++j) {
      double& d = degree[c[j].output][c[j].term];
      d = fired_term[c[j].output][c[j].term] && d > activation ? d : activation;
      fired_term[c[j].output][c[j].term] = true;
      fired[c[j].output] = true;
    }
  }

  const double K_p = defuzzify(m.output[0], degree[0], fired_term[0], fired[0]);
  const double K_d = defuzzify(m.output[1], degree[1], fired_term[1], fired[1]);
  if (!std::isfinite(K_p) || !std::isfinite(K_d)) return {};
  return {K_p, K_d, true};
}

}  // namespace

FuzzyGainScheduler::FuzzyGainScheduler(std::shared_ptr<const detail::FuzzyModel> model)
    : model_(std::move(model)) {}

FuzzyGainScheduler FuzzyGainScheduler::from_string(const std::string& fll, const std::string& source) {
  return FuzzyGainScheduler(std::make_shared<const detail::FuzzyModel>(detail::load_fll(fll, source)));
}

FuzzyGainScheduler FuzzyGainScheduler::from_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec)) {
    throw FuzzyError(path + ": not a regular file");  // a directory opens, then reads nothing
  }
  std::ifstream file(path);
  if (!file) throw FuzzyError(path + ": cannot open FLL file: " + std::strerror(errno));
  std::ostringstream text;
  text << file.rdbuf();
  if (file.bad()) throw FuzzyError(path + ": cannot read FLL file: " + std::strerror(errno));
  return from_string(text.str(), path);
}

Gains FuzzyGainScheduler::evaluate(Axis axis, double e, double de) const noexcept {
  if (!model_) return {};  // moved-from
  const detail::FuzzyModel& m = *model_;
  return evaluate_axis(m.axis[axis == Axis::x ? 0 : 1], m.macheps, e, de);
}

AxisGains FuzzyGainScheduler::evaluate(double e_x, double de_x, double e_y, double de_y) const noexcept {
  return {evaluate(Axis::x, e_x, de_x), evaluate(Axis::y, e_y, de_y)};
}

const std::string& FuzzyGainScheduler::source() const noexcept {
  static const std::string none;
  return model_ ? model_->source : none;
}

}  // namespace hexapod
