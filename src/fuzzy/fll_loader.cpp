// fuzzylite engine -> plain arrays. Everything the evaluation relies on is checked here, so that
// evaluate() needs no checks beyond NaN inputs.
#include <fl/Headers.h>

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "fuzzy_model.hpp"
#include "hexapod/fuzzy/gain_scheduler.hpp"

namespace hexapod::detail {
namespace {

constexpr const char* kInputNames[2][2] = {{"e_x", "de_x"}, {"e_y", "de_y"}};
constexpr const char* kOutputNames[2][2] = {{"K_p_x", "K_d_x"}, {"K_p_y", "K_d_y"}};

// fl::Exception::what() ends with "\n{at file::function() [line:N]}": keep the message only.
std::string clean(const std::string& what) {
  const std::size_t at = what.find("\n{at ");
  std::string text = at == std::string::npos ? what : what.substr(0, at);
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return text;
}

// fuzzylite prints rules it cannot load to stdout while importing; we report them ourselves.
// The switch is fuzzylite's global: loading is a start-up step, not for concurrent use with
// other fuzzylite code.
class QuietFuzzylite {
 public:
  QuietFuzzylite() : was_logging_(fl::fuzzylite::isLogging()) { fl::fuzzylite::setLogging(false); }
  ~QuietFuzzylite() { fl::fuzzylite::setLogging(was_logging_); }
  QuietFuzzylite(const QuietFuzzylite&) = delete;
  QuietFuzzylite& operator=(const QuietFuzzylite&) = delete;

 private:
  bool was_logging_;
};

class Loader {
 public:
  Loader(const fl::Engine& engine, std::string source) : engine_(engine) {
    model_.source = std::move(source);
    model_.macheps = fl::fuzzylite::macheps();
  }

  FuzzyModel run() {
    check_variable_set();
    check_rules_loaded();
    std::string status;
    if (!engine_.isReady(&status)) fail("engine is not ready:\n" + clean(status));
    for (std::size_t a = 0; a < 2; ++a) {
      for (std::size_t k = 0; k < 2; ++k) {
        extract_input(*engine_.getInputVariable(kInputNames[a][k]), model_.axis[a].input[k]);
        extract_output(*engine_.getOutputVariable(kOutputNames[a][k]), model_.axis[a].output[k]);
      }
    }
    for (const fl::RuleBlock* block : engine_.ruleBlocks()) {
      if (block->isEnabled()) extract_block(*block);  // fuzzylite skips disabled blocks too
    }
    for (std::size_t a = 0; a < 2; ++a) {
      if (model_.axis[a].rules.empty()) {
        fail(std::string("no enabled rule drives axis ") + (a == 0 ? "x" : "y"));
      }
    }
    return std::move(model_);
  }

 private:
  [[noreturn]] void fail(const std::string& problem) const {
    throw FuzzyError(model_.source + ": " + problem);
  }

  template <typename Variable>
  void check_names(const std::vector<Variable*>& variables, const char* const (&names)[2][2],
                   const char* kind) const {
    for (const auto& axis : names) {
      for (const char* name : axis) {
        const auto n = std::count_if(variables.begin(), variables.end(),
                                     [&](const Variable* v) { return v->getName() == name; });
        if (n == 0) fail(std::string("missing ") + kind + " variable '" + name + "'");
        if (n > 1) fail(std::string(kind) + " variable '" + name + "' is defined more than once");
      }
    }
    for (const Variable* v : variables) {
      bool expected = false;
      for (const auto& axis : names) {
        for (const char* name : axis) expected = expected || v->getName() == name;
      }
      if (!expected) {
        fail(std::string("unexpected ") + kind + " variable '" + v->getName() + "' (expected " +
             names[0][0] + ", " + names[0][1] + ", " + names[1][0] + ", " + names[1][1] + ")");
      }
      if (!v->isEnabled()) fail(std::string(kind) + " variable '" + v->getName() + "' is disabled");
    }
  }

  void check_variable_set() const {
    check_names(engine_.inputVariables(), kInputNames, "input");
    check_names(engine_.outputVariables(), kOutputNames, "output");
  }

  // The importer keeps a rule it cannot parse (unknown variable or term, bad syntax) as an
  // unloaded rule and only logs why; loading it again gives us fuzzylite's reason.
  void check_rules_loaded() const {
    for (fl::RuleBlock* block : engine_.ruleBlocks()) {
      for (std::size_t r = 0; r < block->numberOfRules(); ++r) {
        fl::Rule* rule = block->getRule(r);
        if (rule->isLoaded()) continue;
        std::string why = "unknown reason";
        try {
          rule->load(&engine_);
        } catch (const std::exception& ex) {
          why = clean(ex.what());
        }
        fail(where(*block, r) + ": " + why);
      }
    }
  }

  static std::string where(const fl::RuleBlock& block, std::size_t r) {
    return "rule " + std::to_string(r + 1) + " of rule block '" + block.getName() + "' (" +
           block.getRule(r)->getText() + ")";
  }

  void check_range(const fl::Variable& v) const {
    if (!std::isfinite(v.getMinimum()) || !std::isfinite(v.getMaximum()) ||
        !(v.getMinimum() < v.getMaximum())) {
      fail("variable '" + v.getName() + "' needs a finite range with minimum < maximum");
    }
  }

  Membership extract_term(const fl::Variable& v, const fl::Term& term) const {
    const std::string what = "term '" + term.getName() + "' of variable '" + v.getName() + "'";
    Membership m;
    if (const auto* t = dynamic_cast<const fl::Triangle*>(&term)) {
      m = {Shape::triangle, t->getVertexA(), t->getVertexB(), t->getVertexC(), 0.0, 1.0};
      if (!(m.a <= m.b && m.b <= m.c && m.a < m.c)) fail(what + ": Triangle needs a <= b <= c, a < c");
    } else if (const auto* z = dynamic_cast<const fl::Trapezoid*>(&term)) {
      m = {Shape::trapezoid, z->getVertexA(), z->getVertexB(), z->getVertexC(), z->getVertexD(), 1.0};
      if (!(m.a <= m.b && m.b <= m.c && m.c <= m.d && m.a < m.d)) {
        fail(what + ": Trapezoid needs a <= b <= c <= d, a < d");
      }
    } else if (const auto* r = dynamic_cast<const fl::Ramp*>(&term)) {
      m = {Shape::ramp, r->getStart(), r->getEnd(), 0.0, 0.0, 1.0};
      if (m.a == m.b) fail(what + ": Ramp needs start != end");
    } else {
      fail(what + ": term type " + term.className() +
           " is not supported (supported: Triangle, Trapezoid, Ramp)");
    }
    m.height = term.getHeight();
    for (double p : {m.a, m.b, m.c, m.d}) {
      if (!std::isfinite(p)) fail(what + ": parameters must be finite");
    }
    if (!(m.height > 0.0 && m.height <= 1.0)) fail(what + ": height must be in (0, 1]");
    return m;
  }

  std::vector<Membership> extract_terms(const fl::Variable& v) const {
    if (v.numberOfTerms() == 0 || v.numberOfTerms() > kMaxTerms) {
      fail("variable '" + v.getName() + "' needs 1 to " + std::to_string(kMaxTerms) + " terms");
    }
    std::vector<Membership> terms;
    for (std::size_t t = 0; t < v.numberOfTerms(); ++t) {
      const fl::Term& term = *v.getTerm(t);
      for (std::size_t u = 0; u < t; ++u) {
        if (v.getTerm(u)->getName() == term.getName()) {
          fail("variable '" + v.getName() + "' has two terms named '" + term.getName() + "'");
        }
      }
      terms.push_back(extract_term(v, term));
    }
    return terms;
  }

  void extract_input(const fl::InputVariable& v, InputModel& out) const {
    check_range(v);
    out.name = v.getName();
    out.minimum = v.getMinimum();
    out.maximum = v.getMaximum();
    out.lock_range = v.isLockValueInRange();
    out.terms = extract_terms(v);
  }

  void extract_output(const fl::OutputVariable& v, OutputModel& out) const {
    check_range(v);
    const std::string what = "output variable '" + v.getName() + "'";
    const auto* centroid = dynamic_cast<const fl::Centroid*>(v.getDefuzzifier());
    if (!centroid) fail(what + ": defuzzifier must be Centroid");
    const int resolution = centroid->getResolution();
    if (resolution < 1 || resolution > kMaxResolution) {
      fail(what + ": Centroid resolution must be 1 to " + std::to_string(kMaxResolution));
    }
    if (!dynamic_cast<const fl::Maximum*>(v.getAggregation())) {
      fail(what + ": aggregation must be Maximum");
    }
    if (v.isLockPreviousValue()) {
      fail(what + ": lock-previous is not supported (it makes the gains depend on history)");
    }
    out.name = v.getName();
    out.minimum = v.getMinimum();
    out.maximum = v.getMaximum();
    out.lock_range = v.isLockValueInRange();
    out.default_value = v.getDefaultValue();
    const std::vector<Membership> terms = extract_terms(v);
    out.terms = terms.size();
    // fl::Centroid::defuzzify: dx = (max - min) / resolution, x_i = min + (i + 0.5) dx.
    const double dx = (out.maximum - out.minimum) / resolution;
    out.x.resize(static_cast<std::size_t>(resolution));
    out.mu.resize(out.terms * out.x.size());
    for (int i = 0; i < resolution; ++i) {
      const double x = out.minimum + (i + 0.5) * dx;
      out.x[static_cast<std::size_t>(i)] = x;
      for (std::size_t t = 0; t < out.terms; ++t) {
        out.mu[t * out.x.size() + static_cast<std::size_t>(i)] =
            membership(terms[t], x, model_.macheps);
      }
    }
  }

  // Which axis and slot a variable is, from its name (checked by check_variable_set).
  static void slot(const std::string& name, const char* const (&names)[2][2], int& axis,
                   int& index) {
    for (int a = 0; a < 2; ++a) {
      for (int k = 0; k < 2; ++k) {
        if (name == names[a][k]) {
          axis = a;
          index = k;
        }
      }
    }
  }

  static std::uint8_t term_index(const fl::Variable& v, const fl::Term* term) {
    for (std::size_t t = 0; t < v.numberOfTerms(); ++t) {
      if (v.getTerm(t) == term) return static_cast<std::uint8_t>(t);
    }
    return 0;  // unreachable: fuzzylite resolved the term from this variable
  }

  void use_axis(int& axis, int a, const std::string& where_) const {
    if (axis >= 0 && axis != a) {
      fail(where_ + ": a rule must use the variables of one axis only (x or y)");
    }
    axis = a;
  }

  // Flattens an 'and' tree of input propositions; anything else is outside our subset.
  void collect(const fl::Expression* node, const std::string& where_, int& axis,
               std::vector<Proposition>& out) const {
    if (node->type() == fl::Expression::Operator) {
      const auto* op = static_cast<const fl::Operator*>(node);
      if (op->name != fl::Rule::andKeyword()) {
        fail(where_ + ": operator '" + op->name + "' is not supported (only 'and')");
      }
      collect(op->left, where_, axis, out);
      collect(op->right, where_, axis, out);
      return;
    }
    const auto* p = static_cast<const fl::Proposition*>(node);
    if (!p->hedges.empty()) fail(where_ + ": hedges are not supported");
    if (p->variable->type() != fl::Variable::Input) {
      fail(where_ + ": the antecedent may only use input variables");
    }
    int a = -1, k = -1;
    slot(p->variable->getName(), kInputNames, a, k);
    use_axis(axis, a, where_);
    out.push_back({static_cast<std::uint8_t>(k), term_index(*p->variable, p->term)});
  }

  void extract_block(const fl::RuleBlock& block) {
    const std::string what = "rule block '" + block.getName() + "'";
    if (block.getConjunction() && !dynamic_cast<const fl::Minimum*>(block.getConjunction())) {
      fail(what + ": conjunction must be Minimum");
    }
    if (!dynamic_cast<const fl::Minimum*>(block.getImplication())) {
      fail(what + ": implication must be Minimum");
    }
    if (!dynamic_cast<const fl::General*>(block.getActivation())) {
      fail(what + ": activation must be General");
    }
    for (std::size_t r = 0; r < block.numberOfRules(); ++r) {
      const fl::Rule& rule = *block.getRule(r);
      const std::string at = where(block, r);
      if (!std::isfinite(rule.getWeight()) || rule.getWeight() < 0.0) {
        fail(at + ": the weight must be finite and not negative");
      }
      int axis = -1;
      std::vector<Proposition> propositions;
      collect(rule.getAntecedent()->getExpression(), at, axis, propositions);
      std::vector<Conclusion> conclusions;
      for (const fl::Proposition* p : rule.getConsequent()->conclusions()) {
        if (!p->hedges.empty()) fail(at + ": hedges are not supported");
        int a = -1, k = -1;
        slot(p->variable->getName(), kOutputNames, a, k);
        use_axis(axis, a, at);
        conclusions.push_back({static_cast<std::uint8_t>(k), term_index(*p->variable, p->term)});
      }
      AxisModel& m = model_.axis[axis];
      RuleModel out;
      out.weight = rule.getWeight();
      out.first_proposition = static_cast<std::uint32_t>(m.propositions.size());
      out.propositions = static_cast<std::uint32_t>(propositions.size());
      out.first_conclusion = static_cast<std::uint32_t>(m.conclusions.size());
      out.conclusions = static_cast<std::uint32_t>(conclusions.size());
      m.propositions.insert(m.propositions.end(), propositions.begin(), propositions.end());
      m.conclusions.insert(m.conclusions.end(), conclusions.begin(), conclusions.end());
      m.rules.push_back(out);
    }
  }

  const fl::Engine& engine_;
  FuzzyModel model_;
};

}  // namespace

FuzzyModel load_fll(const std::string& fll, const std::string& source) {
  std::unique_ptr<fl::Engine> engine;
  {
    QuietFuzzylite quiet;
    try {
      engine.reset(fl::FllImporter().fromString(fll));
    } catch (const std::exception& ex) {
      throw FuzzyError(source + ": malformed FLL: " + clean(ex.what()));
    }
  }
  return Loader(*engine, source).run();
}

}  // namespace hexapod::detail
