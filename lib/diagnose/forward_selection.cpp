#include "diagnose/forward_selection.hpp"

#include <cmath>
#include <cstdio>

#include "diagnose/bias_walk_test.hpp"
#include "diagnose/model_fit.hpp"
#include "diagnose/noise_tests.hpp"
#include "diagnose/score_tests.hpp"

namespace vic {

std::vector<EffectTest> test_effects(const Dataset& dataset, const DiagnosisModel& model, const CalibrationResult& fit,
                                     const ImuNoiseLevel& noise_level, double alpha) {
  std::vector<EffectTest> tests = parametric_effect_tests(fit, model);
  if (!model.has(Effect::kImuNoiseScale)) tests.push_back(imu_noise_scale_test(noise_level, 1.0));
  if (!model.has(Effect::kBiasInstability)) tests.push_back(bias_instability_test(dataset, model, fit));
  if (!model.has(Effect::kOutliers)) tests.push_back(outlier_test(*fit.cameras[0].camera, dataset.cameras[0].frames, fit.pixel_sigma_px));
  rank_and_correct(&tests, alpha);
  return tests;
}

SelectionOutcome forward_select(const Dataset& dataset, const DiagnosisModel& base, const CalibrationResult& base_fit,
                                const ImuNoiseLevel& noise_level, const DiagnosisOptions& options) {
  SelectionOutcome out;
  out.model = base;
  out.fit = base_fit;
  ModelFitRequest request;
  request.pixel_sigma_px = base_fit.pixel_sigma_px;
  request.score_tests = true;
  for (;;) {
    SelectionStep step;
    step.model = out.model.name();
    step.tests = test_effects(dataset, out.model, out.fit, noise_level, options.family_alpha);
    const bool add = !step.tests.empty() && step.tests.front().significant &&
                     static_cast<int>(out.model.added.size()) < options.max_effects;
    if (add) step.added = step.tests.front().effect;
    out.steps.push_back(step);
    if (!add) break;
    const EffectTest& chosen = out.steps.back().tests.front();
    DiagnosisModel next = out.model;
    next.added.push_back(chosen.effect);
    if (chosen.effect == Effect::kImuNoiseScale) next.imu_noise_scale = chosen.estimate(0);
    if (chosen.effect == Effect::kBiasInstability) next.bias_walk_scale = chosen.estimate(0);
    if (options.verbose) {
      std::fprintf(stderr, "diagnose: %s: adding %s (statistic %.4g, dof %d, p %.3g)\n", step.model.c_str(),
                   effect_name(chosen.effect), chosen.statistic, chosen.dof, chosen.p_value);
    }
    // Fit the extended model, then once more with its own corner noise: the base fit's noise
    // (from the camera-only check, or the base model's misfit) absorbs what the added effect now
    // explains. sigma^2 = sum |e|^2 / rows at the fit, the visual rows' ML estimate.
    request.start = &out.fit;
    CalibrationResult fit = fit_model(dataset, next, request);
    const CostParts& c = fit.cost_parts;
    if (c.visual_rows > 0) {
      request.pixel_sigma_px = fit.pixel_sigma_px * std::sqrt(c.visual / c.visual_rows);
      request.start = &fit;
      fit = fit_model(dataset, next, request);
    }
    out.model = std::move(next);
    out.fit = std::move(fit);
  }
  return out;
}

}  // namespace vic
