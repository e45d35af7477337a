// Greedy forward selection (step 4 of the diagnosis): test every effect the model lacks, add the one
// with the strongest evidence if it is significant after Holm's correction over that step's tests,
// refit, and repeat until none is significant. The effects and their tests are those of effects.hpp.
#pragma once

#include <vector>

#include "diagnose/diagnosis.hpp"
#include "diagnose/imu_noise_level.hpp"
#include "models/dataset.hpp"

namespace vic {

struct SelectionOutcome {
  std::vector<SelectionStep> steps;
  DiagnosisModel model;          // the final model
  CalibrationResult fit;         // its fit
};

// `base_fit`: the base model's fit of `dataset` (with score tests), whose corner noise the first
// extended fit starts from (each extended model then re-estimates it from its own visual residuals);
// `noise_level`: measured on the same part of the data.
SelectionOutcome forward_select(const Dataset& dataset, const DiagnosisModel& base, const CalibrationResult& base_fit,
                                const ImuNoiseLevel& noise_level, const DiagnosisOptions& options);

// All tests of `model` at its fit, ranked and corrected (one step's table).
std::vector<EffectTest> test_effects(const Dataset& dataset, const DiagnosisModel& model, const CalibrationResult& fit,
                                     const ImuNoiseLevel& noise_level, double alpha);

}  // namespace vic
