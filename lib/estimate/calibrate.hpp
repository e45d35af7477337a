// Entry point of the estimators: runs a backend on a dataset.
#pragma once

#include <Eigen/Core>
#include <optional>

#include "estimate/batch_system.hpp"
#include "estimate/parameter_groups.hpp"
#include "estimate/result.hpp"
#include "models/dataset.hpp"

namespace vic {

struct CalibrationOptions {
  vic_imu_model imu_model = VIC_IMU_CALIBRATED;
  bool estimate_timeshift = true;
  int max_iterations = 50;
  int verbose = 0;  // 1: progress on stderr

  // Parameter groups held fixed at their initial values: a bit mask of param_group_bit(ParamGroup).
  // A fixed group is not estimated and escapes the observability check. (estimate_timeshift = false
  // is the same as fixing kTimeshift.)
  unsigned fixed_groups = 0;
  // Initial values (and the values of fixed groups). Unset: the rotation and the time shift come
  // from the initialisation (or 0 for a time shift that is not estimated), the translation is 0, the
  // IMU intrinsics are ideal (S = I, T_g = 0).
  std::optional<Eigen::Matrix4d> initial_T_cam_imu;
  std::optional<double> initial_timeshift;
  std::optional<ImuIntrinsics> initial_imu;
  // Corner noise (px per axis); 0: estimated by the camera-only consistency check.
  double pixel_sigma_px = 0.0;
  // |g| in m/s^2 (conventions: g_W = (0, 0, -g)).
  double gravity = 9.81;
  // batch-ml: how the sparse normal equations are solved (both give the same step to rounding;
  // bench_batch_ml compares their speed).
  BatchSolverMethod batch_solver = BatchSolverMethod::kBlockElimination;
};

// Throws vic::Error: VIC_ERROR_BAD_INPUT (unusable data), VIC_ERROR_NOT_OBSERVABLE,
// VIC_ERROR_DIVERGED, or VIC_ERROR_NOT_IMPLEMENTED for a backend not built yet.
CalibrationResult calibrate(const Dataset& dataset, vic_backend backend, const CalibrationOptions& options);

}  // namespace vic
