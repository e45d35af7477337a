#include "detect/target_model.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>

namespace vic {

bool TargetModel::fit(const CameraModel& camera, const std::vector<Observation>& points,
                      const std::vector<int>& group, double huber_px, bool rolling_shutter,
                      double radius_m) {
  camera_ = &camera;
  radius_ = radius_m;
  const size_t n = points.size();
  p_T_.resize(n);
  std::vector<Eigen::Vector2d> uv(n);
  for (size_t i = 0; i < n; ++i) {
    p_T_[i] = points[i].p_T;
    uv[i] = points[i].uv;
  }
  group_ = group;
  if (!fit_plane_pose(camera, p_T_, uv, huber_px, rolling_shutter, &pose_fit_, &pose_)) return false;
  residual_.assign(n, Eigen::Vector2d::Zero());
  projects_.assign(n, 0);
  for (size_t i = 0; i < n; ++i) {
    Eigen::Vector2d projection;
    if (camera.project(pose_fit_.point_in_camera(p_T_[i], uv[i].y()), &projection)) {
      residual_[i] = uv[i] - projection;
      projects_[i] = 1;
    }
  }
  local_.resize(n);
  for (size_t i = 0; i < n; ++i) {
    local_[i] = projects_[i] ? (residual_[i] - correction(p_T_[i], group_[i])).norm()
                             : std::numeric_limits<double>::infinity();
  }
  return true;
}

Eigen::Vector2d TargetModel::correction(const Eigen::Vector3d& p_T, int group) const {
  // Weighted least squares of r(q) = a + B (q - p) over the neighbours; the correction is a.
  Eigen::Matrix3d N = Eigen::Matrix3d::Zero();
  Eigen::Matrix<double, 3, 2> b = Eigen::Matrix<double, 3, 2>::Zero();
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  double weight = 0.0;
  int neighbours = 0;
  for (size_t j = 0; j < p_T_.size(); ++j) {
    if (!projects_[j] || group_[j] == group) continue;
    const Eigen::Vector2d d = (p_T_[j] - p_T).head<2>();
    const double distance2 = d.squaredNorm();
    if (distance2 >= radius_ * radius_) continue;
    const double w = 1.0 - std::sqrt(distance2) / radius_;
    const Eigen::Vector3d x(1.0, d.x() / radius_, d.y() / radius_);
    N += w * x * x.transpose();
    b += w * x * residual_[j].transpose();
    mean += w * residual_[j];
    weight += w;
    ++neighbours;
  }
  if (neighbours < kMinNeighbours) return Eigen::Vector2d::Zero();
  // Neighbours all on one line give no gradient across it: their weighted mean then.
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(N);
  if (neighbours < kMinNeighboursForGradient || ldlt.rcond() < 1e-6) return mean / weight;
  return ldlt.solve(b).row(0).transpose();
}

bool TargetModel::predict(const Eigen::Vector3d& p_T, const Eigen::Vector2d& correction,
                          Eigen::Vector2d* uv) const {
  if (!pose_fit_.project(*camera_, p_T, uv)) return false;
  *uv += correction;
  return true;
}

}  // namespace vic
