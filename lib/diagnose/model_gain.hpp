// Step 5 of the diagnosis: how much the extended model gains on data it was not fitted to. Each
// model's calibration (extrinsics, time shift, IMU intrinsics, line delay, camera, noise scales) is
// held fixed at its estimation-part fit; the validation frames' states and the target's tilt are
// refitted; the validation cost is that fit's normalised cost (cost per degree of freedom, ~1 when
// the model explains the data), with the visual and inertial parts per row beside it.
// The cost compares models with the same noise model only: a looser noise model (imu_noise_scale,
// bias_instability, a larger corner noise) lowers it whether or not it is right. So the gain also
// holds each model's held-out -2 ln likelihood, the frame states integrated out by Laplace's
// approximation (diagnose/bias_walk_test.hpp):
//   C + ln det A + 2 n_visual ln sigma_px + 2 n_white ln s_noise + 2 n_walk ln s_walk
// (up to terms common to both models: the stated densities, the intervals' lengths, 2 pi), which
// ranks models with different noise too (Gaussian corners; the robust loss of `outliers` and the
// corners each model's camera-only check removes make it approximate there).
#pragma once

#include "diagnose/diagnosis.hpp"
#include "models/dataset.hpp"

namespace vic {

// Throws what vic::calibrate throws.
ModelGain measure_gain(const Dataset& validation, const DiagnosisModel& base, const CalibrationResult& base_fit,
                       const DiagnosisModel& extended, const CalibrationResult& extended_fit);

}  // namespace vic
