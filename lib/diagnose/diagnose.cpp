#include "diagnose/diagnose.hpp"

#include <chrono>
#include <cstdio>

#include "common/error.hpp"
#include "diagnose/data_split.hpp"
#include "diagnose/forward_selection.hpp"
#include "diagnose/imu_noise_level.hpp"
#include "diagnose/model_fit.hpp"
#include "diagnose/model_gain.hpp"
#include "diagnose/simulated_comparison.hpp"

namespace vic {

Diagnosis diagnose(const Dataset& dataset, const DiagnosisOptions& options) {
  const auto t_start = std::chrono::steady_clock::now();
  if (!(options.family_alpha > 0.0 && options.family_alpha < 1.0)) {
    throw Error(VIC_ERROR_INVALID_ARGUMENT, "diagnose: the family-wise level must lie in (0, 1)");
  }
  if (!(options.estimation_fraction > 0.0 && options.estimation_fraction < 1.0)) {
    throw Error(VIC_ERROR_INVALID_ARGUMENT, "diagnose: the estimation fraction must lie in (0, 1)");
  }
  if (options.simulation_replicas == 1 || options.simulation_replicas < 0) {
    throw Error(VIC_ERROR_INVALID_ARGUMENT, "diagnose: simulation_replicas must be 0 or >= 2");
  }
  if (options.max_effects < 0) {
    throw Error(VIC_ERROR_INVALID_ARGUMENT, "diagnose: max_effects must be >= 0");
  }
  const DatasetSplit split = split_dataset(dataset, options.estimation_fraction);
  const ImuNoiseLevel level =
      measure_imu_noise_level(split.estimation, split.estimation.cameras[0].frames.front().t_ns, split.split_ns);

  ModelFitRequest request;
  request.score_tests = true;
  request.residual_details = options.simulation_replicas > 0;
  Diagnosis d;
  d.base_model = options.base.name();
  d.family_alpha = options.family_alpha;
  d.base_fit = fit_model(split.estimation, options.base, request);
  d.pixel_sigma_px = d.base_fit.pixel_sigma_px;
  d.estimation_frames = d.base_fit.frames_used;
  if (options.verbose) {
    std::fprintf(stderr, "diagnose: base model %s on %d frames: normalised cost %.4f, corner noise %.3f px\n",
                 d.base_model.c_str(), d.base_fit.frames_used, d.base_fit.normalized_cost, d.pixel_sigma_px);
  }

  if (options.simulation_replicas > 0) {
    d.simulation_comparison = compare_with_simulation(split.estimation, options.base, d.base_fit,
                                                      options.simulation_replicas, options.family_alpha, 1);
  }

  SelectionOutcome sel = forward_select(split.estimation, options.base, d.base_fit, level, options);
  d.steps = std::move(sel.steps);
  d.effects = d.steps.front().tests;
  d.consistent = d.effects.empty() || !d.effects.front().significant;
  d.causes = sel.model.added;
  d.extended = sel.model;
  d.extended_model = sel.model.name();
  d.extended_fit = std::move(sel.fit);
  d.gain = measure_gain(split.validation, options.base, d.base_fit, d.extended, d.extended_fit);
  d.runtime_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return d;
}

}  // namespace vic
