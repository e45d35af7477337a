// The batch-ml backend: Nikolic et al. 2016, maximum-likelihood calibration of camera-IMU
// extrinsics, time shift and IMU intrinsics.
//
// Pipeline:
//  1. Input checks: a camera that sees the target, IMU samples without gaps over the frames, IMU
//     noise densities (imu.yaml) > 0; else vic::Error(VIC_ERROR_BAD_INPUT, "FILE:LINE: reason").
//  2. Camera-only consistency check (camera_only.hpp): per-frame target poses, spurious corners
//     removed, the corner noise estimated (unless CalibrationOptions::pixel_sigma_px is given).
//  3. Initialisation without a user guess (init.hpp): the time shift by correlating angular-rate
//     magnitudes over +-0.2 s, the camera-IMU rotation by Horn's closed form, a gyro bias; frame
//     states from the poses (velocities by central differences, accel bias 0); gravity in the
//     target frame from the specific force integrated over all intervals.
//  4. Gauss-Newton on the sparse problem (batch_problem.hpp, batch_system.hpp) with a
//     Levenberg-Marquardt safeguard (Nielsen's damping update), re-linearised (and the IMU
//     re-integrated) only at trial estimates, until the predicted decrease of the cost is below
//     kFinalStepDecrease: that last step (its Mahalanobis length below one sigma) is taken and
//     linearised once more, so the covariance and every residual statistic are those of the
//     returned estimate.
//  5. The parameters' marginal covariance from the Schur complement, and the observability check
//     (observability.hpp) at the initial and the final estimate: an estimated group that the data
//     do not determine is vic::Error(VIC_ERROR_NOT_OBSERVABLE) naming it and the missing motion.
// One camera (dataset.cameras[0]); a dataset with more is VIC_ERROR_NOT_IMPLEMENTED.
#pragma once

#include "estimate/calibrate.hpp"

namespace vic {

// Predicted decreases of the cost (chi-square units, i.e. the squared Mahalanobis length of the step).
constexpr double kFinalStepDecrease = 1.0;
constexpr double kConvergedDecrease = 1e-6;

CalibrationResult calibrate_batch_ml(const Dataset& dataset, const CalibrationOptions& options);

}  // namespace vic
