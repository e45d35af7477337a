// Step 5 of the diagnosis: how much the extended model gains on data it was not fitted to. Each
// model's calibration (extrinsics, time shift, IMU intrinsics, line delay, camera, noise scales) is
// held fixed at its estimation-part fit; the validation frames' states and the target's tilt are
// refitted; the validation cost is that fit's normalised cost (cost per degree of freedom, ~1 when
// the model explains the data), with the visual and inertial parts per row beside it.
#pragma once

#include "diagnose/diagnosis.hpp"
#include "models/dataset.hpp"

namespace vic {

// Throws what vic::calibrate throws.
ModelGain measure_gain(const Dataset& validation, const DiagnosisModel& base, const CalibrationResult& base_fit,
                       const DiagnosisModel& extended, const CalibrationResult& extended_fit);

}  // namespace vic
