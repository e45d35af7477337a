#include "estimate/camera_only.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>

#include "detect/pose_fit.hpp"
#include "math/so3.hpp"

namespace vic {

CameraOnlyOptions camera_only_options(double pixel_sigma_px, double outlier_rejection_sigmas) {
  CameraOnlyOptions co;
  co.pixel_sigma_px = pixel_sigma_px;
  co.outlier_sigmas =
      outlier_rejection_sigmas > 0.0 ? outlier_rejection_sigmas : std::numeric_limits<double>::infinity();
  return co;
}
namespace {

constexpr int kMaxRemovalRounds = 10;
// Huber bound of the first fits, before the noise is known, in px: wide enough to be least squares
// for sub-pixel corner noise, narrow enough that a gross outlier does not drag the pose.
constexpr double kInitialHuberPx = 1.0;

constexpr int kMaxTrackIterations = 8;
// Converged when the step (rad, and m relative to the distance) moves the corners by < 1e-3 px.
constexpr double kTrackConverged = 1e-6;

struct FrameWork {
  std::vector<double> residuals;  // |e| per inlier, in the order of FramePoseFit::inliers
};

// Gauss-Newton with Huber weights (the IRLS of detect/pose_fit.hpp) from an initial pose of the
// camera in the target frame, e.g. the previous frame's: a few iterations instead of a fit from
// scratch. Returns false if a point leaves the camera's domain or it does not converge.
bool track(const CameraModel& camera, const Frame& frame, double huber_px, FramePoseFit* f, FrameWork* w) {
  Eigen::Matrix3d R = f->R_T_C.transpose();  // R_C_T
  Eigen::Vector3d t = -R * f->p_T_C;          // t_C_T
  const size_t n = f->inliers.size();
  w->residuals.resize(n);
  for (int iteration = 0; iteration <= kMaxTrackIterations; ++iteration) {
    Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Zero();
    for (size_t i = 0; i < n; ++i) {
      const Observation& o = frame.observations[f->inliers[i]];
      const Eigen::Vector3d Rp = R * o.p_T;
      Eigen::Vector2d uv;
      Matrix23d d_uv_d_pC;
      if (!camera.project(Rp + t, &uv, &d_uv_d_pC)) return false;
      const Eigen::Vector2d e = uv - o.uv;
      const double r = e.norm();
      w->residuals[i] = r;
      const double weight = r <= huber_px ? 1.0 : huber_px / r;
      Eigen::Matrix<double, 2, 6> J;
      J.leftCols<3>() = -d_uv_d_pC * skew(Rp);  // R <- Exp(d) R
      J.rightCols<3>() = d_uv_d_pC;
      A.noalias() += weight * J.transpose() * J;
      b.noalias() -= weight * J.transpose() * e;
    }
    if (iteration == kMaxTrackIterations) return false;
    const Eigen::Matrix<double, 6, 1> d = A.ldlt().solve(b);
    if (!d.allFinite()) return false;
    R = Exp(Eigen::Vector3d(d.head<3>())) * R;
    t += d.tail<3>();
    if (d.head<3>().norm() + d.tail<3>().norm() / (1.0 + t.norm()) < kTrackConverged) {
      // The residuals are those before this last step (it moves them by less than 1e-3 px).
      f->R_T_C = R.transpose();
      f->p_T_C = -f->R_T_C * t;
      return true;
    }
  }
  return false;
}

bool fit(const CameraModel& camera, const Frame& frame, double huber_px, FramePoseFit* f, FrameWork* w) {
  std::vector<Eigen::Vector3d> p_T;
  std::vector<Eigen::Vector2d> uv;
  p_T.reserve(f->inliers.size());
  uv.reserve(f->inliers.size());
  for (int i : f->inliers) {
    p_T.push_back(frame.observations[i].p_T);
    uv.push_back(frame.observations[i].uv);
  }
  PlanePose pose;
  if (!fit_plane_pose(camera, p_T, uv, huber_px, /*rolling_shutter=*/false, &pose, &w->residuals)) return false;
  for (double r : w->residuals) {
    if (!std::isfinite(r)) return false;
  }
  f->R_T_C = pose.R_cam_target.transpose();
  f->p_T_C = -f->R_T_C * pose.t_cam_target;
  return true;
}

}  // namespace

CameraOnlyFit fit_camera_only(const CameraModel& camera, const std::vector<Frame>& frames,
                              const CameraOnlyOptions& options) {
  CameraOnlyFit out;
  const int n = static_cast<int>(frames.size());
  out.frames.resize(n);
  std::vector<FrameWork> work(n);
  const double huber = options.pixel_sigma_px > 0.0 ? 3.0 * options.pixel_sigma_px : kInitialHuberPx;

  // Each frame from the pose extrapolated from the two previous frames (constant velocity; from the
  // previous pose alone after a gap) when the previous one is valid and the median residual stays
  // small; from scratch otherwise.
  for (int k = 0; k < n; ++k) {
    FramePoseFit& f = out.frames[k];
    const int m = static_cast<int>(frames[k].observations.size());
    if (m < options.min_corners) continue;
    f.inliers.resize(m);
    for (int i = 0; i < m; ++i) f.inliers[i] = i;
    if (k > 0 && out.frames[k - 1].valid) {
      const FramePoseFit& a = out.frames[k - 1];
      f.R_T_C = a.R_T_C;
      f.p_T_C = a.p_T_C;
      if (k > 1 && out.frames[k - 2].valid) {
        const FramePoseFit& b = out.frames[k - 2];
        const double ratio = static_cast<double>(frames[k].t_ns - frames[k - 1].t_ns) /
                             static_cast<double>(frames[k - 1].t_ns - frames[k - 2].t_ns);
        if (ratio > 0.5 && ratio < 2.0) {
          f.R_T_C = a.R_T_C * Exp(ratio * Log(b.R_T_C.transpose() * a.R_T_C));
          f.p_T_C = a.p_T_C + ratio * (a.p_T_C - b.p_T_C);
        }
      }
      if (track(camera, frames[k], huber, &f, &work[k])) {
        std::vector<double> r = work[k].residuals;
        std::nth_element(r.begin(), r.begin() + static_cast<long>(r.size() / 2), r.end());
        if (r[r.size() / 2] <= huber) {
          f.valid = true;
          continue;
        }
      }
    }
    f.valid = fit(camera, frames[k], huber, &f, &work[k]);
  }

  // Robust noise estimate: median |e| = sigma sqrt(2 ln 2) for 2-D Gaussian errors.
  double sigma = options.pixel_sigma_px;
  if (!(sigma > 0.0)) {
    std::vector<double> scaled;
    for (int k = 0; k < n; ++k) {
      if (!out.frames[k].valid) continue;
      const double m = static_cast<double>(work[k].residuals.size());
      const double dof_scale = std::sqrt(2.0 * m / (2.0 * m - 6.0));
      for (double r : work[k].residuals) scaled.push_back(r * dof_scale);
    }
    if (!scaled.empty()) {
      auto mid = scaled.begin() + static_cast<long>(scaled.size() / 2);
      std::nth_element(scaled.begin(), mid, scaled.end());
      sigma = *mid / std::sqrt(2.0 * std::log(2.0));
    }
  }
  const double bound = options.outlier_sigmas * sigma;

  // Remove the corners beyond the bound and refit, until every residual is within it.
  for (int k = 0; k < n; ++k) {
    FramePoseFit& f = out.frames[k];
    if (!f.valid) continue;
    const int before = static_cast<int>(f.inliers.size());
    for (int round = 0; round < kMaxRemovalRounds && f.valid; ++round) {
      std::vector<int> kept;
      kept.reserve(f.inliers.size());
      for (size_t i = 0; i < f.inliers.size(); ++i) {
        if (work[k].residuals[i] <= bound) kept.push_back(f.inliers[i]);
      }
      if (kept.size() == f.inliers.size()) break;
      f.inliers.swap(kept);
      if (static_cast<int>(f.inliers.size()) < options.min_corners) {
        f.valid = false;
        break;
      }
      f.valid = track(camera, frames[k], 3.0 * sigma, &f, &work[k]) || fit(camera, frames[k], 3.0 * sigma, &f, &work[k]);
    }
    if (f.valid) out.removed_corners += before - static_cast<int>(f.inliers.size());
  }

  double sum_sq = 0.0, dof = 0.0;
  for (int k = 0; k < n; ++k) {
    FramePoseFit& f = out.frames[k];
    if (!f.valid) {
      f.inliers.clear();
      ++out.dropped_frames;
      out.dropped_frame_corners += static_cast<int>(frames[k].observations.size());
      continue;
    }
    double s = 0.0;
    for (double r : work[k].residuals) s += r * r;
    f.rms_px = std::sqrt(s / (2.0 * static_cast<double>(f.inliers.size())));
    sum_sq += s;
    dof += 2.0 * static_cast<double>(f.inliers.size()) - 6.0;
  }
  out.sigma_px = options.pixel_sigma_px > 0.0 ? options.pixel_sigma_px : (dof > 0.0 ? std::sqrt(sum_sq / dof) : 0.0);
  return out;
}

}  // namespace vic
