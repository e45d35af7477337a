// The pose of a planar target from its detected corners, through any camera model: the check that
// rejects inconsistent detections (a wrong id, a corner on clutter) by their reprojection residual.
//
// Initial value: the plane homography in bearing space, b_i x (H (x_i, y_i, 1)) = 0 with b_i the
// unprojected corner and H ~ [r1 r2 t] (direct linear transform on normalised target coordinates),
// orthonormalised. Then Gauss-Newton on the reprojection error
//   e_i = project(R p_i + t) - uv_i,   R <- Exp(d_theta) R,  t <- t + d_t,
//   de_i / d(d_theta, d_t) = d_uv_d_pC [-(R p_i)^ , I],
// with Huber weights (k = huber_px) so that a gross outlier does not drag the pose.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "models/camera.hpp"

namespace vic {

struct PlanePose {
  Eigen::Matrix3d R_cam_target = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t_cam_target = Eigen::Vector3d::Zero();
};

// Fits the pose to n >= 4 correspondences p_T[i] (z = 0) <-> uv[i]. residuals_px (resized to n):
// |e_i| at the solution (infinity where the point does not project). Returns false when no pose
// can be found (degenerate points, bearings without preimage, no convergence).
bool fit_plane_pose(const CameraModel& camera, const std::vector<Eigen::Vector3d>& p_T,
                    const std::vector<Eigen::Vector2d>& uv, double huber_px, PlanePose* pose,
                    std::vector<double>* residuals_px);

}  // namespace vic
