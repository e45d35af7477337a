// The batch-ml least-squares problem (Nikolic 2016 eqs. 19-25): its frames, which parameters are
// estimated, and its linearisation into the normal equations of batch_system.hpp.
//
// Unknowns: the 15-dim error state of every frame (imu_integration.hpp), then the estimated
// parameters in the order of the full parameter vector (parameter_groups.hpp) with the fixed ones
// left out. Error terms, each whitened (eqs. 22, 23):
//  - visual: every corner of frame k, e / sigma_px (batch_factors.hpp visual_residual);
//  - inertial: every pair of consecutive frames, L^-1 e with Q_nav = L L^T for the attitude,
//    position and velocity rows and e_b / sigma_b for the bias rows (inertial_residual), where the
//    prediction integrates the IMU over [t_k-1 + timeshift, t_k + timeshift] (imu_integration.hpp).
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "estimate/batch_factors.hpp"
#include "estimate/batch_system.hpp"
#include "estimate/imu_integration.hpp"
#include "estimate/parameter_groups.hpp"
#include "models/camera.hpp"
#include "models/dataset.hpp"

namespace vic {

struct BatchFrame {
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
  double cost = 0.0;           // sum of squared whitened residuals
  double visual_cost = 0.0;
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
               double sigma_px, unsigned estimated_groups);

  int num_frames() const { return static_cast<int>(frames_.size()); }
  int num_params() const { return static_cast<int>(full_index_.size()); }
  const std::vector<BatchFrame>& frames() const { return frames_; }
  // Full-vector index of each estimated parameter (increasing).
  const std::vector<int>& full_index() const { return full_index_; }
  unsigned estimated_groups() const { return estimated_groups_; }
  double sigma_px() const { return sigma_px_; }

  // Evaluates every error term and its Jacobians at `at` into out (resized as needed). Returns false
  // if an interval leaves the IMU's time span (the time shift moved too far).
  bool linearize(const BatchEstimate& at, BatchLinearization* out) const;

  // at <- at [+] step (states and the estimated parameters).
  void apply(const BatchStep& step, BatchEstimate* at) const;

 private:
  const CameraModel& camera_;
  const ImuIntegrator& imu_;
  std::vector<BatchFrame> frames_;
  double sigma_px_;
  unsigned estimated_groups_;
  std::vector<int> full_index_;
  std::array<int, kFullParamDim> column_;  // active column of a full index, or -1
};

}  // namespace vic
