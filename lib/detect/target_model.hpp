// Where the target's points appear in the image, from the points detected so far: the target's
// planar pose through the camera model (pose_fit.hpp, rolling shutter optional), plus a smooth
// correction for what the pose cannot explain (intrinsics not quite right, a board not quite flat,
// a rolling shutter beyond constant velocity). The
// correction at a target point p comes from the pose residuals r = uv - projection of the detected
// points of OTHER groups (tags, or checkerboard corners) within `radius` of p on the target: the
// value at p of the plane r(q) = a + B (q - p) fitted to them by least squares with weights
// 1 - distance / radius (their weighted mean when fewer than kMinNeighboursForGradient or all on a
// line; no correction with fewer than kMinNeighbours). A point's local
// residual |uv - predict(p, its group)| thus measures how it disagrees with its neighbours: large
// for a wrong id or a corner on clutter, near the noise for a good corner even when the pose alone
// is pixels off.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "detect/pose_fit.hpp"
#include "models/camera.hpp"
#include "models/dataset.hpp"

namespace vic {

class TargetModel {
 public:
  static constexpr int kMinNeighbours = 3;
  static constexpr int kMinNeighboursForGradient = 6;

  // Fits the model to points (group[i] the group of points[i]); huber_px is the pose fit's Huber
  // threshold. False when no pose fits (fewer than 4 points, degenerate, no convergence).
  bool fit(const CameraModel& camera, const std::vector<Observation>& points, const std::vector<int>& group,
           double huber_px, bool rolling_shutter, double radius_m);

  // The predicted pixel position of target point p_T, leaving the points of `group` out of the
  // correction (-1: none). False when p_T does not project.
  bool predict(const Eigen::Vector3d& p_T, int group, Eigen::Vector2d* uv) const {
    return predict(p_T, correction(p_T, group), uv);
  }
  // The same with a correction computed once for nearby points (the correction is smooth).
  bool predict(const Eigen::Vector3d& p_T, const Eigen::Vector2d& correction, Eigen::Vector2d* uv) const;
  // The correction (px) at p_T from the points of groups other than `group`.
  Eigen::Vector2d correction(const Eigen::Vector3d& p_T, int group) const;

  // Per fitted point: its local residual (px; infinity where it does not project) and its residual
  // from the pose alone.
  const std::vector<double>& local_residuals() const { return local_; }
  const std::vector<double>& pose_residuals() const { return pose_; }

 private:

  const CameraModel* camera_ = nullptr;
  PlanePose pose_fit_;
  double radius_ = 0.0;
  std::vector<Eigen::Vector3d> p_T_;
  std::vector<int> group_;
  std::vector<Eigen::Vector2d> residual_;  // uv - projection (zero where it does not project)
  std::vector<uint8_t> projects_;
  std::vector<double> local_, pose_;
};

}  // namespace vic
