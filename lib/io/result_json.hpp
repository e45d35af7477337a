// The calibration result as the JSON object of conventions "Calibration result" (`vic calibrate
// --json`), the same content as YAML, and the JSON read back (reports, truth comparisons).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "estimate/result.hpp"

namespace vic {

// The conventions' keys: vic_version, backend, imu_model, converged, iterations, runtime_s,
// cameras[{name, T_cam_imu (4x4 rows), timeshift_cam_imu, line_delay (null when not modelled),
// sigma_rotation_rad, sigma_translation_m, sigma_timeshift_s}], imu{gyro_scale_misalignment,
// gyro_g_sensitivity, accel_scale_misalignment (3x3 rows), gyro_bias, accel_bias}, gravity_target,
// residuals{reprojection_rms_px, normalized_cost}; and the keys added since (conventions: "more may
// be added"): residuals{visual_normalized_cost, gyro_rms_rad_s, accel_rms_m_s2, imu_normalized_cost,
// pixel_sigma_px, outliers_removed, frames_used, frames_dropped} and observability[{name,
// dimension, estimated, observable, sigma[dimension], worst_sigma, threshold, missing_motion (null
// when observable)}], and for ekf-pem results only validation{frames, count, mean, variance, log_likelihood,
// ljung_box{statistic, dof, p_value, critical_95}, histogram{edges, counts, expected_normal},
// initial_guess (the same object at the initial guess, without initial_guess; null when the EKF
// failed there)}: the validation part's normalised innovations (Hol 2010 Sec. 5, Fig. 7;
// estimate/ekf_validation.hpp). Doubles survive dump() and parse() exactly.
nlohmann::json result_to_json(const CalibrationResult& r);

// Any result object (result_to_json's, or one with keys added, e.g. "gates") as YAML: yaml-cpp's
// emitter, numbers as shortest round-trip decimals that YAML 1.1 readers take for floats.
std::string json_to_yaml(const nlohmann::json& j);
// json_to_yaml(result_to_json(r)).
std::string result_to_yaml(const CalibrationResult& r);

// The inverse of result_to_json: every key required, with its type and shape; numbers finite,
// sigmas >= 0, T_cam_imu rigid, imu_model a known name. `file` names the source in messages
// ("FILE: cameras[0].T_cam_imu: reason"; JSON values carry no line numbers). The keys added after
// the conventions' first set are optional (older results lack them). Fields the JSON does not hold
// (cov_extrinsic, camera, parameter covariance, timing) keep their defaults.
CalibrationResult result_from_json(const nlohmann::json& j, const std::string& file);

}  // namespace vic
