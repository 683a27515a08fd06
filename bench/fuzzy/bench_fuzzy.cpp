// One control tick's gain scheduling (both axes) with our evaluate() and with fuzzylite's
// Engine::process() on the same FLL and the same inputs.
#include <benchmark/benchmark.h>
#include <fl/Headers.h>

#include <fstream>
#include <memory>
#include <sstream>
#include <vector>

#include "hexapod/fuzzy/gain_scheduler.hpp"

namespace {

std::string fll_text() {
  std::ifstream file(std::string(HEXAPOD_CONFIG_DIR) + "/fuzzy_pd.fll");
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

struct Input {
  double e_x, de_x, e_y, de_y;
};

// A sweep over the input ranges, so every rule fires somewhere.
std::vector<Input> inputs() {
  std::vector<Input> v;
  for (int i = 0; i < 64; ++i) {
    const double u = -1.0 + 2.0 * i / 63.0;
    v.push_back({40.0 * u, -150.0 * u * u + 75.0, -30.0 * u, 200.0 * u});
  }
  return v;
}

void BM_FuzzyGainScheduler_evaluate(benchmark::State& state) {
  const hexapod::FuzzyGainScheduler s = hexapod::FuzzyGainScheduler::from_string(fll_text());
  const std::vector<Input> in = inputs();
  std::size_t k = 0;
  for (auto _ : state) {
    const Input& x = in[k++ % in.size()];
    hexapod::AxisGains g = s.evaluate(x.e_x, x.de_x, x.e_y, x.de_y);
    benchmark::DoNotOptimize(g);
  }
}
BENCHMARK(BM_FuzzyGainScheduler_evaluate);

void BM_fuzzylite_Engine_process(benchmark::State& state) {
  std::unique_ptr<fl::Engine> engine(fl::FllImporter().fromString(fll_text()));
  fl::InputVariable* in_vars[4] = {engine->getInputVariable("e_x"), engine->getInputVariable("de_x"),
                                   engine->getInputVariable("e_y"), engine->getInputVariable("de_y")};
  fl::OutputVariable* out_vars[4] = {engine->getOutputVariable("K_p_x"), engine->getOutputVariable("K_d_x"),
                                     engine->getOutputVariable("K_p_y"), engine->getOutputVariable("K_d_y")};
  const std::vector<Input> in = inputs();
  std::size_t k = 0;
  for (auto _ : state) {
    const Input& x = in[k++ % in.size()];
    in_vars[0]->setValue(x.e_x);
    in_vars[1]->setValue(x.de_x);
    in_vars[2]->setValue(x.e_y);
    in_vars[3]->setValue(x.de_y);
    engine->process();
    double out[4] = {out_vars[0]->getValue(), out_vars[1]->getValue(), out_vars[2]->getValue(),
                     out_vars[3]->getValue()};
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_fuzzylite_Engine_process);

}  // namespace

BENCHMARK_MAIN();
