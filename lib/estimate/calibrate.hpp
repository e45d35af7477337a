// Entry point of the estimators: runs a backend on a dataset.
#pragma once

#include "estimate/result.hpp"
#include "models/dataset.hpp"

namespace vic {

struct CalibrationOptions {
  vic_imu_model imu_model = VIC_IMU_CALIBRATED;
  bool estimate_timeshift = true;
  int max_iterations = 50;
  int verbose = 0;  // 1: progress on stderr
};

// Throws vic::Error: VIC_ERROR_BAD_INPUT (unusable data), VIC_ERROR_NOT_OBSERVABLE,
// VIC_ERROR_DIVERGED, or VIC_ERROR_NOT_IMPLEMENTED for a backend not built yet.
CalibrationResult calibrate(const Dataset& dataset, vic_backend backend, const CalibrationOptions& options);

}  // namespace vic
