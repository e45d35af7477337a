#include "diagnose/score_tests.hpp"

#include <cmath>
#include <string>

#include "common/error.hpp"
#include "diagnose/distributions.hpp"

namespace vic {

std::vector<EffectTest> parametric_effect_tests(const CalibrationResult& fit, const DiagnosisModel& model) {
  std::vector<EffectTest> tests;
  for (int i = 0; i < kNumEffects; ++i) {
    const Effect e = static_cast<Effect>(i);
    const std::optional<ParamGroup> g = effect_group(e);
    if (!g || model.has(e)) continue;
    const char* group = param_group_name(*g);
    const ScoreTest* score = nullptr;
    for (const ScoreTest& s : fit.score_tests) {
      if (s.name == group) score = &s;
    }
    if (score == nullptr) {
      throw Error(VIC_ERROR_INTERNAL, std::string("diagnose: the fit has no score test of group ") + group);
    }
    EffectTest t;
    t.effect = e;
    t.method = "score";
    t.dof = score->dof;
    t.statistic = std::max(score->statistic, 0.0);
    t.p_value = chi_square_sf(t.statistic, t.dof);
    t.log_p_value = chi_square_log_sf(t.statistic, t.dof);
    t.estimate = score->estimate;
    if (score->dof == 1 && t.statistic > 0.0 && score->step.size() == 1) {
      t.sigma = Eigen::VectorXd::Constant(1, std::abs(score->step(0)) / std::sqrt(t.statistic));
    }
    tests.push_back(std::move(t));
  }
  return tests;
}

}  // namespace vic
