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

  // Groups estimated in addition to the imu_model's preset (bits of param_group_bit, e.g.
  // kLineDelay, kCameraIntrinsics, kGyroScale alone with imu_model calibrated). They pass the
  // observability check like the others. fixed_groups wins over extra_groups.
  unsigned extra_groups = 0;
  // Initial (or fixed) rolling-shutter line delay, s/row (default 0: global shutter).
  std::optional<double> initial_line_delay;
  // Multiply the imu.yaml densities: imu_noise_scale the white-noise densities (gyroscope and
  // accelerometer noise_density), bias_walk_scale the random-walk densities.
  double imu_noise_scale = 1.0;
  double bias_walk_scale = 1.0;
  // Robust loss on each corner's normalised residual r = |e| / sigma_px (2 rows), threshold k in
  // sigmas: Huber rho(r^2) = r^2 (r <= k), 2 k r - k^2 (r > k); Cauchy rho = k^2 ln(1 + r^2 / k^2).
  // Iteratively reweighted least squares: each linearisation weighs a corner by rho'(r^2) (Huber
  // min(1, k / r), Cauchy 1 / (1 + r^2 / k^2)) and the Levenberg-Marquardt test uses the robust cost.
  // The covariance is (J^T W J)^-1 with the final weights: for the inliers (weight 1) it is the ML
  // covariance of the Gaussian model; down-weighted corners count as less informative, which is
  // the sandwich covariance's leading term but not exact for heavy-tailed errors.
  // The camera-only check removes corners beyond this many sigmas before the solve (camera_only.hpp);
  // 0: keeps every corner (then only the robust loss guards against outliers).
  double outlier_rejection_sigmas = 5.0;
  enum class RobustLoss { kNone, kHuber, kCauchy };
  RobustLoss robust_loss = RobustLoss::kNone;
  double robust_threshold_sigmas = 3.0;
  // Fill CalibrationResult::score_tests (one linearisation of the full model at the estimate).
  bool score_tests = false;
  // Fill CalibrationResult::details (per corner, per IMU interval, per frame) at the estimate.
  bool keep_residual_details = false;
};

// Throws vic::Error: VIC_ERROR_BAD_INPUT (unusable data), VIC_ERROR_NOT_OBSERVABLE,
// VIC_ERROR_DIVERGED, or VIC_ERROR_NOT_IMPLEMENTED for a backend not built yet.
CalibrationResult calibrate(const Dataset& dataset, vic_backend backend, const CalibrationOptions& options);

}  // namespace vic
