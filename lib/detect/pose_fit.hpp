// The pose of a planar target from its detected corners, through any camera model: the check that
// rejects inconsistent detections (a wrong id, a corner on clutter) by their reprojection residual.
//
// Initial value: the plane homography in bearing space, b_i x (H (x_i, y_i, 1)) = 0 with b_i the
// unprojected corner and H ~ [r1 r2 t] (direct linear transform on normalised target coordinates),
// orthonormalised. Then Gauss-Newton on the reprojection error
//   e_i = project(R p_i + t) - uv_i,   R <- Exp(d_theta) R,  t <- t + d_t,
//   de_i / d(d_theta, d_t) = d_uv_d_pC [-(R p_i)^ , I],
// with Huber weights (k = huber_px) so that a gross outlier does not drag the pose.
//
// Rolling shutter (optional, with at least kMinPointsForRollingShutter points): each point is seen
// at the pose of its own image row v, the pose moving at constant velocity during the readout,
//   p_C = Exp(tau w) R p + t + tau u,   tau = v - row0  (rows; row0 = H/2),
// with (w, u) the rotation (rad/row) and translation (m/row) per row estimated too (12 parameters,
// de/dw ~= -tau d_uv_d_pC [p_C - t - tau u]^, de/du = tau d_uv_d_pC), under a weak zero-mean prior
// (kVelocityPriorSigma per row) that only settles directions the points leave undetermined. A
// global-shutter image simply gets velocities near zero.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "models/camera.hpp"

namespace vic {

constexpr size_t kMinPointsForRollingShutter = 12;
constexpr double kVelocityPriorSigma = 1e-3;  // rad/row and m/row

struct PlanePose {
  Eigen::Matrix3d R_cam_target = Eigen::Matrix3d::Identity();  // at row0
  Eigen::Vector3d t_cam_target = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_per_row = Eigen::Vector3d::Zero();  // rolling shutter: rad/row
  Eigen::Vector3d u_per_row = Eigen::Vector3d::Zero();  // rolling shutter: m/row
  double row0 = 0.0;

  // A target point in the camera frame as image row `row` sees it.
  Eigen::Vector3d point_in_camera(const Eigen::Vector3d& p_T, double row) const;
  // Its projection: the row is the fixed point of row = v(projection) (a few iterations).
  bool project(const CameraModel& camera, const Eigen::Vector3d& p_T, Eigen::Vector2d* uv) const;
};

// Fits the pose to n >= 4 correspondences p_T[i] (z = 0) <-> uv[i] (with the rolling-shutter
// velocities when rolling_shutter and n >= kMinPointsForRollingShutter). residuals_px (resized to
// n): |e_i| at the solution (infinity where the point does not project). Returns false when no
// pose can be found (degenerate points, bearings without preimage, no convergence).
bool fit_plane_pose(const CameraModel& camera, const std::vector<Eigen::Vector3d>& p_T,
                    const std::vector<Eigen::Vector2d>& uv, double huber_px, bool rolling_shutter,
                    PlanePose* pose, std::vector<double>* residuals_px);

}  // namespace vic
