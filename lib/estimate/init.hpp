// Initialisation of the batch-ml estimator without a user guess: the time shift from the angular
// rates' magnitudes, the camera-IMU rotation from the rates themselves (Hol 2010 Theorem 1), and a
// gyro bias, all from the camera-only target poses.
//
// Camera rates: between consecutive frames k, k+1 with poses R_T_C, the rotation vector
//   theta_C = Log(R_T_C,k^T R_T_C,k+1)                  (in C, over [t_k, t_k+1] on the camera clock)
// and on the IMU clock, over [t_k + s, t_k+1 + s], the integrated gyro rotation theta_B (model S_g = I,
// T_g = 0). For the calibrated rotation theta_C = R_C_B (theta_B - b_g dt).
//  - Time shift: s maximises the correlation over intervals of |theta_C| / dt with
//    |integral of the gyro over [t_k + s, t_k+1 + s]| / dt (magnitudes do not depend on R_C_B), on a
//    grid of kTimeshiftCoarseStep over [-range, range] (the correlation peak of rate signals of a few
//    Hz is tens of ms wide), then of kTimeshiftGridStep around its best point, refined by a parabola
//    through the best three.
//  - Rotation: Horn's closed form (math/horn.hpp) on the mean-free rates, which removes b_g; then
//    b_g = mean(theta_B / dt) - R_C_B^T mean(theta_C / dt).
// Failures name the parameter group and the motion that is missing (vic::Error NOT_OBSERVABLE).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "estimate/imu_integration.hpp"

namespace vic {

constexpr double kTimeshiftCoarseStep = 4e-3;  // s
constexpr double kTimeshiftGridStep = 2e-4;    // s

// A camera rotation between two frames (camera clock, seconds from the integrator's t0).
struct CameraRotationInterval {
  double t0 = 0.0, t1 = 0.0;
  Eigen::Vector3d theta_C = Eigen::Vector3d::Zero();
};

// Intervals between consecutive poses no further apart than max_dt. R_T_C[k] and t[k] of frames with
// a pose, in time order.
std::vector<CameraRotationInterval> camera_rotation_intervals(const std::vector<double>& t,
                                                              const std::vector<Eigen::Matrix3d>& R_T_C,
                                                              double max_dt);

struct TimeshiftEstimate {
  double timeshift = 0.0;
  double correlation = 0.0;  // at the optimum
  int intervals = 0;         // used in the correlation
};

// Searches [-range, range] (s). Throws vic::Error(VIC_ERROR_NOT_OBSERVABLE) naming the time shift
// when the rates do not vary, too few intervals are covered by the IMU, or the best correlation lies
// at the edge of the range.
TimeshiftEstimate estimate_timeshift(const ImuIntegrator& imu, const std::vector<CameraRotationInterval>& intervals,
                                     double range);

struct RotationEstimate {
  Eigen::Matrix3d R_C_B = Eigen::Matrix3d::Identity();
  Eigen::Vector3d b_g = Eigen::Vector3d::Zero();
  double relative_gap = 0.0;         // Horn's eigenvalue gap (HornResult::relative_gap)
  Eigen::Vector3d rate_rms_C = Eigen::Vector3d::Zero();  // rms of the mean-free camera rates along their principal axes
  int pairs = 0;
};

// Throws vic::Error(VIC_ERROR_NOT_OBSERVABLE) naming the extrinsic rotation when the camera does not
// rotate, or rotates about one axis only.
RotationEstimate estimate_rotation(const ImuIntegrator& imu, const std::vector<CameraRotationInterval>& intervals,
                                   double timeshift);

}  // namespace vic
