// The batch-ml least-squares problem (Nikolic 2016 eqs. 19-25): its frames, which parameters are
// estimated, and its linearisation into the normal equations of batch_system.hpp.
//
// Unknowns: the 15-dim error state of every frame (imu_integration.hpp), then the estimated
// parameters in the order of the full parameter vector (parameter_groups.hpp) with the fixed ones
// left out. Error terms, each whitened (eqs. 22, 23):
//  - visual: every corner of frame k, e / sigma_px (batch_factors.hpp visual_residual_factored; with
//    a rolling shutter or the camera's intrinsics free, visual_residual_rolling), under the robust
//    loss of BatchRobustLoss (iteratively reweighted);
//  - inertial: every pair of consecutive frames, L^-1 e with Q_nav = L L^T for the attitude,
//    position and velocity rows and e_b / sigma_b for the bias rows (inertial_residual), where the
//    prediction integrates the IMU over [t_k-1 + timeshift, t_k + timeshift] (imu_integration.hpp).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "estimate/batch_factors.hpp"
#include "estimate/batch_system.hpp"
#include "estimate/imu_integration.hpp"
#include "estimate/parameter_groups.hpp"
#include "estimate/result.hpp"
#include "models/camera.hpp"
#include "models/dataset.hpp"

namespace vic {

// Robust loss on a corner's normalised residual (calibrate.hpp CalibrationOptions::robust_loss).
struct BatchRobustLoss {
  enum class Kind { kNone, kHuber, kCauchy };
  Kind kind = Kind::kNone;
  double threshold = 3.0;  // k, in sigmas
  // rho(r2) and its derivative (the IRLS weight) for r2 = |e|^2 / sigma^2.
  double rho(double r2) const;
  double weight(double r2) const;
};

struct BatchFrame {
  int64_t t_ns = 0;                       // camera stamp
  double t_cam = 0.0;                     // camera stamp, s from the integrator's t0
  std::vector<Observation> observations;  // inliers of the camera-only check
};

struct BatchEstimate {
  std::vector<NavState> states;  // one per frame
  BatchParameters params;
};

// One linearisation: the normal equations and the cost with its parts.
struct BatchLinearization {
  BatchNormalEquations eq;
  double cost = 0.0;           // sum of squared whitened residuals (the visual ones under the robust loss)
  double visual_cost = 0.0;    // visual part of cost (robust)
  CostParts parts;             // the cost in its parts (result.hpp)
  double inertial_cost = 0.0;
  double sum_sq_px = 0.0;      // sum of squared pixel errors
  int visual_rows = 0;         // 2 per corner used
  int inertial_rows = 0;       // 15 per interval
  int corners_skipped = 0;     // corners outside the camera model's domain at this estimate
  Eigen::Vector3d sum_sq_rate = Eigen::Vector3d::Zero();   // (e_theta / dt)^2 per axis
  Eigen::Vector3d sum_sq_accel = Eigen::Vector3d::Zero();  // (e_v / dt)^2 per axis
  double integration_s = 0.0;  // time spent integrating
  double total_s = 0.0;        // time of the whole linearisation
};

class BatchProblem {
 public:
  // estimated_groups: bit mask of param_group_bit().
  BatchProblem(const CameraModel& camera, const ImuIntegrator& imu, std::vector<BatchFrame> frames,
               double sigma_px, unsigned estimated_groups, BatchRobustLoss loss = BatchRobustLoss());

  int num_frames() const { return static_cast<int>(frames_.size()); }
  int num_params() const { return static_cast<int>(full_index_.size()); }
  const std::vector<BatchFrame>& frames() const { return frames_; }
  // Full-vector index of each estimated parameter (increasing).
  const std::vector<int>& full_index() const { return full_index_; }
  unsigned estimated_groups() const { return estimated_groups_; }
  double sigma_px() const { return sigma_px_; }

  // Evaluates every error term and its Jacobians at `at` into out (resized as needed). Returns false
  // if an interval leaves the IMU's time span (the time shift moved too far).
  // With details non-null, also the per-corner and per-interval residuals (their frame indices are
  // this problem's; the frame states are left to the caller).
  bool linearize(const BatchEstimate& at, BatchLinearization* out, ResidualDetails* details = nullptr) const;
  const ParamLayout& layout() const { return layout_; }

  // at <- at [+] step (states and the estimated parameters).
  void apply(const BatchStep& step, BatchEstimate* at) const;

 private:
  const CameraModel& camera_;
  const ImuIntegrator& imu_;
  std::vector<BatchFrame> frames_;
  double sigma_px_;
  unsigned estimated_groups_;
  BatchRobustLoss loss_;
  ParamLayout layout_;
  std::vector<int> full_index_;
};

}  // namespace vic
