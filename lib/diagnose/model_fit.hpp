// Fitting one diagnosis model with the batch-ml estimator.
//
// The corner noise is given to the estimator (not re-estimated by its camera-only check) so that the
// score tests of a fit and the gain's validation fit use the model's own noise. With Gaussian
// errors, -2 ln L = cost + sum over noise terms of rows x ln(variance) + const (Nikolic 2016 eq. 22:
// the cost is the negative log-likelihood).
#pragma once

#include "diagnose/effects.hpp"
#include "estimate/result.hpp"
#include "models/dataset.hpp"

namespace vic {

struct ModelFitRequest {
  double pixel_sigma_px = 0.0;            // 0: estimated by the camera-only check (the base fit)
  const CalibrationResult* start = nullptr;  // warm start (a fit of a sub-model), or none
  bool score_tests = false;
  bool residual_details = false;          // keep CalibrationResult::details
};

// Throws what vic::calibrate throws.
CalibrationResult fit_model(const Dataset& dataset, const DiagnosisModel& model, const ModelFitRequest& request);


}  // namespace vic
