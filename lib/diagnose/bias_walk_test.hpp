// The bias_instability test: is the biases' random walk stronger than imu.yaml states?
//
// The cost alone cannot tell: the MAP cost falls whenever the walk is loosened (the walk rows'
// weights fall and the frame states' biases follow the data more closely). The test therefore uses
// the marginal likelihood of the walk's scale s (the random-walk densities x s), the frame states
// and parameters integrated out by Laplace's approximation (Tierney & Kadane 1986):
//   -2 ln p(z | s) ~ f(s) = C(s) + ln det A(s) + n_w ln s^2 + const,
// C(s) the cost at the fit with the walk scaled by s (the sum of squared whitened residuals, Nikolic
// 2016 eq. 22; the sum of CalibrationResult::cost_parts), A(s) = J^T J the whitened
// information over the frame states and the estimated parameters at that fit
// (CalibrationResult::log_det_information), and n_w the walk rows, whose Gaussian normalising terms
// ln(s^2 sigma_b^2 dt) carry n_w ln s^2 (the corner and white-noise rows' terms do not depend on s;
// the small dependence of the white-noise covariances on the fitted states is neglected).
//
// With u = ln s, the one-sided likelihood ratio (a walk weaker than stated is no instability)
//   statistic LR = f(0) - min_{u >= 0} f(u),  dof 1,
// is under s = 1 the mixture 1/2 chi-square(0) + 1/2 chi-square(1) (Self & Liang 1987, a parameter
// on its boundary), so p = P(chi-square(1) > LR) / 2 for LR > 0 and 1 otherwise.
// Estimate: s^ = exp(u^), u^ the vertex of the parabola through the three best points of the
// search; 1-sigma by the curvature of f (-2 ln L) in u and the delta method, s^ sqrt(2 / f''(u^)).
// Search: f at u = 0, ln 2, 2 ln 2, ... until it rises (at most s = 2^10), then successive
// parabolic interpolation in the bracket. Each point is a fit of the model (warm-started from
// `fit`, its corner noise held), ~3-8 fits per test.
#pragma once

#include "diagnose/effect_test.hpp"
#include "estimate/result.hpp"
#include "models/dataset.hpp"

namespace vic {

// f(u) of one fit with walk scale exp(u) relative to the model's (the constant left out).
double bias_walk_marginal_objective(const CalibrationResult& fit, double log_scale);

// `fit`: the fit of `dataset` by `model` (which must not contain bias_instability: then
// VIC_ERROR_INVALID_ARGUMENT). Throws what vic::calibrate throws for the fit at s = 1.
EffectTest bias_instability_test(const Dataset& dataset, const DiagnosisModel& model, const CalibrationResult& fit);

}  // namespace vic
