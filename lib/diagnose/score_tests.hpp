// The parametric effects' tests: the estimator's score (Lagrange-multiplier) tests of the groups a
// fit held fixed (estimate/result.hpp ScoreTest), read off the current model's fit. Rao's statistic
// is chi-square(dof) at the fixed value when the model holds; the estimate is the group's value
// after one Gauss-Newton step of the extended model, and for a one-dimensional group its 1-sigma is
// |step| / sqrt(statistic) (the score statistic of one parameter is step^2 / var(step)).
#pragma once

#include <vector>

#include "diagnose/effect_test.hpp"
#include "estimate/result.hpp"

namespace vic {

// One test per parametric effect the model does not contain. Throws vic::Error(VIC_ERROR_INTERNAL)
// when the fit lacks a score test for one of them (the fit must be run with score tests).
std::vector<EffectTest> parametric_effect_tests(const CalibrationResult& fit, const DiagnosisModel& model);

}  // namespace vic
