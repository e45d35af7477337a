// The diagnosis vocabulary (conventions.md "Diagnosis"): the unmodelled effects vic tests for, and the
// model they extend. A model is a base (IMU model preset, time shift on or off) plus the effects the
// forward selection added; each effect maps onto the batch-ml estimator's options:
//
//   effect              test                                   extended model
//   timeshift           score test of group timeshift          + group timeshift
//   gyro_scale          score test of group gyro_scale         + group gyro_scale
//   gyro_misalignment   score test of group gyro_misalignment  + group gyro_misalignment
//   gyro_g_sensitivity  score test of group gyro_g_sensitivity + group gyro_g_sensitivity
//   accel_scale         score test of group accel_scale        + group accel_scale
//   accel_misalignment  score test of group accel_misalignment + group accel_misalignment
//   rolling_shutter     score test of group line_delay         + group line_delay
//   camera_intrinsics   score test of group camera_intrinsics  + group camera_intrinsics
//   imu_noise_scale     white-noise level of the raw samples   densities and walks x the estimate
//                       (diagnose/imu_noise_level.hpp)
//   bias_instability    marginal-likelihood ratio of the bias  random-walk densities x the estimate
//                       walk's scale (diagnose/bias_walk_test.hpp)
//   outliers            corners beyond 10 sigma of a camera-only robust (Huber) corner loss
//                       pose fit, against the Gaussian
//                       expectation (diagnose/noise_tests.hpp)
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "estimate/calibrate.hpp"
#include "estimate/parameter_groups.hpp"
#include "vic/vic.h"

namespace vic {

enum class Effect : int {
  kTimeshift = 0,
  kGyroScale,
  kGyroMisalignment,
  kGyroGSensitivity,
  kAccelScale,
  kAccelMisalignment,
  kRollingShutter,
  kCameraIntrinsics,
  kImuNoiseScale,
  kBiasInstability,
  kOutliers,
};
constexpr int kNumEffects = 11;

// The stable names of conventions.md ("timeshift", ..., "outliers").
const char* effect_name(Effect e);
bool effect_from_name(const std::string& name, Effect* e);
// The estimator's parameter group of a parametric effect; empty for the noise effects.
std::optional<ParamGroup> effect_group(Effect e);

// The model: base preset and time shift, plus added effects (imu_noise_scale with its value).
struct DiagnosisModel {
  vic_imu_model imu_model = VIC_IMU_CALIBRATED;
  bool base_timeshift = false;
  std::vector<Effect> added;        // in the order added
  double imu_noise_scale = 1.0;     // with kImuNoiseScale: densities and walks x this
  double bias_walk_scale = 1.0;     // with kBiasInstability: walks x this (too)

  bool has(Effect e) const;
  // The parameter groups the model estimates beyond extrinsics and gravity.
  unsigned estimated_groups() const;
  // Whether the base model already contains the effect (it is then never tested).
  bool base_contains(Effect e) const;
  // "calibrated-no-timeshift" for the base alone; the extended model adds "+effect" per added effect
  // in the order added, and a time shift added drops "-no-timeshift" ("calibrated+timeshift").
  std::string name() const;
};

// "calibrated", "calibrated-no-timeshift", "scale-misalignment[-no-timeshift]",
// "scale-misalignment-gsens[-no-timeshift]". Returns false for any other name.
bool diagnosis_model_from_name(const std::string& name, DiagnosisModel* model);

// The estimator's options for a model: its groups, noise scales and loss, the corner noise fixed at
// pixel_sigma_px (0: estimated by the camera-only check), warm-started from `start` when given (a fit
// of a sub-model: its extrinsics, time shift, IMU intrinsics and line delay).
CalibrationOptions model_options(const DiagnosisModel& model, double pixel_sigma_px, const CalibrationResult* start);

}  // namespace vic
