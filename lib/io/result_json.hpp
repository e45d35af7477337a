// The calibration result as the JSON object of conventions "Calibration result" (`vic calibrate
// --json`), the same content as YAML, and the JSON read back (reports, truth comparisons).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "estimate/result.hpp"

namespace vic {

// Exactly the conventions' keys: vic_version, backend, imu_model, converged, iterations,
// runtime_s, cameras[{name, T_cam_imu (4x4 rows), timeshift_cam_imu, line_delay (null when not
// modelled), sigma_rotation_rad, sigma_translation_m, sigma_timeshift_s}], imu{gyro_scale_misalignment,
// gyro_g_sensitivity, accel_scale_misalignment (3x3 rows), gyro_bias, accel_bias}, gravity_target,
// residuals{reprojection_rms_px, normalized_cost}. Doubles survive dump() and parse() exactly.
nlohmann::json result_to_json(const CalibrationResult& r);

// result_to_json's object as YAML (yaml-cpp's emitter; numbers as shortest round-trip decimals).
std::string result_to_yaml(const CalibrationResult& r);

// The inverse of result_to_json: every key required, with its type and shape; numbers finite,
// sigmas >= 0, T_cam_imu rigid, imu_model a known name. `file` names the source in messages
// ("FILE: cameras[0].T_cam_imu: reason"; JSON values carry no line numbers). Fields the JSON does not
// hold (cov_extrinsic, camera) keep their defaults.
CalibrationResult result_from_json(const nlohmann::json& j, const std::string& file);

}  // namespace vic
