// What `vic noise` reports: the JSON object of `vic noise --json` and the comment lines that head
// the imu.yaml it writes.
//
// JSON (keys stable, more may be added):
//   { "vic_version": "0.1.0",
//     "gyroscope_noise_density": ..., "gyroscope_random_walk": ...,          Kalibr's imu.yaml keys:
//     "accelerometer_noise_density": ..., "accelerometer_random_walk": ...,  the worst axis of each
//     "update_rate": 200.0,                                                  triad; Hz
//     "source": "...", "samples": 360001, "duration_s": 1800.0,
//     "gyroscope": { "unit": "rad/s",
//                    "worst_axis": { "noise_density": "z", "random_walk": "x" },
//                    "random_walk_is_upper_bound": false,
//                    "axes": { "x": { "mean": ..., "noise_density": ..., "noise_density_ci95": [lo, hi],
//                                     "random_walk": ..., "random_walk_ci95": [lo, hi],
//                                     "random_walk_resolved": true,
//                                     "bias_instability": ..., "rate_ramp": ...,
//                                     "allan_fit": { "noise_density": ..., "random_walk": ...,
//                                                    "bias_instability": ..., "rate_ramp": ... } },
//                              "y": {...}, "z": {...} } },
//     "accelerometer": { "unit": "m/s^2", ... },
//     "allan": { "tau_s": [...],
//                "gyroscope": { "x": { "adev": [...], "adev_ci95_low": [...], "adev_ci95_high": [...],
//                                      "edf": [...], "fit_adev": [...], "model_adev": [...] }, ... },
//                "accelerometer": {...} },
//     "warnings": ["..."] }
// noise_density / random_walk per axis are the maximum-likelihood values (95 % intervals);
// bias_instability and rate_ramp come from the four-term Allan fit (no interval); fit_adev is that
// fit and model_adev the maximum-likelihood white + random-walk model that calibration uses.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "estimate/noise_identification.hpp"

namespace vic {

nlohmann::ordered_json noise_identification_json(const NoiseIdentification& result);

// Comment lines for the imu.yaml (without the leading "#"): provenance, the per-axis values with
// their intervals, the warnings.
std::vector<std::string> noise_identification_yaml_comments(const NoiseIdentification& result);

}  // namespace vic
