#include "hexapod/service/fuzzy_schedule.hpp"

#include "hexapod/fuzzy/gain_scheduler.hpp"

namespace hexapod::service {
namespace {

class FuzzySchedule final : public GainSchedule {
 public:
  explicit FuzzySchedule(FuzzyGainScheduler s) : s_(std::move(s)) {}
  PdGains gains(double e_x, double de_x, double e_y, double de_y) const noexcept override {
    const AxisGains g = s_.evaluate(e_x, de_x, e_y, de_y);
    return {g.x.K_p, g.y.K_p, g.x.K_d, g.y.K_d};
  }

 private:
  FuzzyGainScheduler s_;
};

}  // namespace

std::unique_ptr<GainSchedule> load_fuzzy_schedule(const std::string& fll_path) {
  return std::make_unique<FuzzySchedule>(FuzzyGainScheduler::from_file(fll_path));
}

}  // namespace hexapod::service
