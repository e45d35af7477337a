// Tests of the two noise effects that need no refit.
//
// imu_noise_scale: the pooled white-noise ratio r_bar of diagnose/imu_noise_level.hpp against the
//   model's squared scale s^2: z = (r_bar / s^2 - 1) / sqrt(35 / (54 N)), statistic z^2 ~ chi-square(1).
//   Estimate: the actual / stated density sqrt(r_bar), 1-sigma by the delta method.
// outliers: gross corner errors. Each frame's target pose is refitted to its corners alone
//   (estimate/camera_only.hpp) with the model's corner noise sigma and the bound c = 10 sigma: a
//   bound far beyond what a mismodelled camera or shutter leaves in the pose fit's residuals (a few
//   sigma), so that the test sees gross errors, not the other effects. For Gaussian corners
//   |e|^2 / sigma^2 is chi-square(2), so the expected count among N corners is lambda =
//   N exp(-c^2 / 2) (~2e-22 N). The count k is Poisson(lambda) under the model: p = P(X >= k),
//   statistic the Poisson likelihood ratio 2 (k ln(k / lambda) - (k - lambda)) (dof 1).
//   Estimate: the outlier fraction k / N, 1-sigma sqrt(k) / N (0 for k = 0: empty).
#pragma once

#include "diagnose/effect_test.hpp"
#include "diagnose/imu_noise_level.hpp"
#include "models/camera.hpp"
#include "models/dataset.hpp"

namespace vic {

EffectTest imu_noise_scale_test(const ImuNoiseLevel& level, double model_scale);

// `frames`: the frames the model was fitted to; `camera`: the model's camera; sigma_px: its noise.
EffectTest outlier_test(const CameraModel& camera, const std::vector<Frame>& frames, double sigma_px);

}  // namespace vic
