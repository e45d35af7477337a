// The diagnosis as the JSON object of conventions.md "Diagnosis" (`vic diagnose --json`).
#pragma once

#include <nlohmann/json.hpp>

#include "diagnose/diagnosis.hpp"

namespace vic {

// The conventions' keys: base_model, consistent, effects[{name, statistic, dof, p_value, estimate}]
// (ranked, strongest evidence first), cause (null when consistent), causes, extended_model,
// gain{validation_cost_base, validation_cost_extended}; and the keys added beside them: vic_version,
// family_alpha, pixel_sigma_px, estimation_frames, runtime_s; per effect method, log_p_value,
// p_adjusted, significant, sigma; gain{validation_rms_px_base, validation_rms_px_extended,
// visual_variance_base, visual_variance_extended, inertial_variance_base, inertial_variance_extended,
// validation_frames, validation_neg2_log_likelihood_base / _extended, rotation_change_rad[3], translation_change_m[3], sigma_rotation_rad[3],
// sigma_translation_m[3]}; steps[{model, added (null at the last), effects[...]}]; base_fit and extended_fit (the calibration
// result objects of io/result_json.hpp); simulation_comparison (null when not run): {method, replicas,
// family_alpha, consistent, statistics[{name, measured, simulated_mean, simulated_sigma, z, p_value,
// p_adjusted, significant}] (diagnose/residual_statistics.hpp names them), spectra{axes[8], bands[3],
// band_edges_nyquist[4], measured[8][3], simulated_mean[8][3]} (relative band powers,
// diagnose/residual_spectra.hpp), measured_region_mean_du / _dv / _corners [3][3] (image rows top
// first)}. An estimate of one component is a number, of several an array, null when the test gives
// none; likewise sigma.
nlohmann::json diagnosis_to_json(const Diagnosis& d);

}  // namespace vic
