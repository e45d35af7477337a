// Strapdown integration of the IMU between two camera frames with the error-state transition Phi,
// the noise covariance Q and the parameter Jacobians J of Nikolic 2016 eq. 21.
//
// Navigation frame: the target frame T (the estimator's world; gravity g_T is a parameter). The
// nominal state x = (R_T_B, p_T_B, v_T_B, b_g, b_a) (Nikolic 2016 eq. 11). Error state
// dx = (dtheta, dp, dv, db_g, db_a) in R^15 with the attitude error on the left, in T:
//   R_T_B = Exp(dtheta) R^_T_B,  p = p^ + dp,  v = v^ + dv,  b = b^ + db.
//
// IMU model (conventions, Nikolic 2016 eq. 10), inverted for the body rates:
//   a_B = S_a^-1 (a~ - b_a),   w_B = S_g^-1 (w~ - T_g a_B - b_g).
// Measurements are stamped on the IMU clock; the interval [t_a, t_b] is given on that clock (the
// camera stamps plus timeshift_cam_imu). The samples are refined once, at construction: in the middle
// of each pair of neighbouring samples a node whose value is the cubic through the four nearest
// samples (Lagrange, at their actual times; the quadratic through three at either end; the plain
// average where neighbouring spacings differ by more than 2x). Interpolating to O(h^4) this halves
// the steps of the scheme below, which cuts its O(h^2) discretisation error by 4 for twice the work
// (Nikolic 2016: "higher order methods may be used"). Nodes are t_a, the refined samples strictly
// inside (t_a, t_b), and t_b; at t_a and t_b the refined samples are linearly interpolated
// (Nikolic 2016 Sec. IV-C-3). One step over [t_i, t_i+1] (h = t_i+1 - t_i) is the trapezoidal
// (mid-point) rule:
//   R' = R Exp(h (w_i + w_i+1) / 2),    f_i = R a_i,  f_i+1 = R' a_i+1,
//   v' = v + h (f_i + f_i+1) / 2 + h g_T,
//   p' = p + h v + h^2 (f_i + f_i+1) / 4 + h^2 g_T / 2.
// Phi and J are the exact derivatives of this discrete map (finite-difference checked); Q is its
// first-order noise covariance for white gyro / accel noise of the imu.yaml densities (the bias
// random walk enters the bias rows only, Q_b = sigma_b^2 (t_b - t_a)).
//
// Parameter vector of J (kImuParamDim columns), the same order everywhere in the estimator:
//   [timeshift_cam_imu | S_g lower triangle (0,0) (1,0) (1,1) (2,0) (2,1) (2,2) | T_g row-major (9)
//    | S_a row-major (9)].
// The time-shift column is d/d(timeshift) of the end state when both interval ends move with the
// shift (the interpolated end samples and the first and last step lengths change with it).
// Gravity enters linearly: d(p, v)_end / d g_T = ((t_b - t_a)^2 / 2, t_b - t_a) I, left to the caller.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "models/dataset.hpp"
#include "models/imu_model.hpp"

namespace vic {

struct NavState {
  Eigen::Matrix3d R_T_B = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_T_B = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_T_B = Eigen::Vector3d::Zero();
  Eigen::Vector3d b_g = Eigen::Vector3d::Zero();
  Eigen::Vector3d b_a = Eigen::Vector3d::Zero();
};

constexpr int kImuParamTimeshift = 0;
constexpr int kImuParamSg = 1;   // 6 entries of the lower triangle
constexpr int kImuParamTg = 7;   // 9 entries
constexpr int kImuParamSa = 16;  // 9 entries
constexpr int kImuParamDim = 25;

// The (row, col) of S_g's lower-triangle entry i (0..5), in the order of the parameter vector.
void sg_entry(int i, int* row, int* col);

struct ImuPrediction {
  NavState end;          // nominal state at t_b (biases as at t_a)
  double dt = 0.0;       // t_b - t_a
  // d(dtheta, dp, dv)_end / d dx_start (15 columns; the bias rows of Phi are the identity).
  Eigen::Matrix<double, 9, 15> Phi_nav = Eigen::Matrix<double, 9, 15>::Zero();
  // d(dtheta, dp, dv)_end / d(imu parameters) (the bias rows of J are zero).
  Eigen::Matrix<double, 9, kImuParamDim> J_nav = Eigen::Matrix<double, 9, kImuParamDim>::Zero();
  // Covariance of (dtheta, dp, dv)_end given x_start (Nikolic 2016 Q_k, nav part).
  Eigen::Matrix<double, 9, 9> Q_nav = Eigen::Matrix<double, 9, 9>::Zero();
  // Bias random-walk variances over the interval (Q_k's bias part is diagonal).
  double var_b_g = 0.0;
  double var_b_a = 0.0;
};

class ImuIntegrator {
 public:
  // samples: strictly increasing stamps; times are taken relative to t0_ns (in seconds).
  ImuIntegrator(const std::vector<ImuSample>& samples, int64_t t0_ns, const ImuNoise& noise);

  double t_first() const { return t_.front(); }
  double t_last() const { return t_.back(); }
  // The refined samples (2 n - 1 for n measured ones).
  int num_samples() const { return static_cast<int>(t_.size()); }
  double time(int i) const { return t_[i]; }
  const Eigen::Vector3d& gyro(int i) const { return gyro_[i]; }
  const Eigen::Vector3d& accel(int i) const { return accel_[i]; }

  // Integrates from x_start at t_a to t_b (IMU clock, seconds from t0). Requires
  // t_first() <= t_a < t_b <= t_last() and at least two samples; returns false otherwise.
  // kNone: only out->end and out->dt; kState: also Phi_nav, Q and the time-shift column of J_nav
  // (its S_g, T_g, S_a columns zero); kAll: every column of J_nav.
  // The body rate w_B = S_g^-1 (w~ - T_g a_B - b_g), a_B = S_a^-1 (a~ - b_a) at time t (IMU clock),
  // the refined samples linearly interpolated, with x's biases (Nikolic 2016 eq. 10 inverted);
  // t is clamped to the samples' span.
  Eigen::Vector3d body_rate(double t, const NavState& x, const ImuIntrinsics& imu) const;

  enum class Jacobians { kNone, kState, kAll };
  bool integrate(double t_a, double t_b, const NavState& x_start, const ImuIntrinsics& imu,
                 const Eigen::Vector3d& g_T, Jacobians jacobians, ImuPrediction* out) const;

 private:
  template <bool kImuParams>
  void integrate_with_jacobians(double t_a, double t_b, const NavState& x_start, const ImuIntrinsics& imu,
                                const Eigen::Vector3d& g_T, ImuPrediction* out) const;
  void integrate_nominal(double t_a, double t_b, const NavState& x_start, const ImuIntrinsics& imu,
                         const Eigen::Vector3d& g_T, ImuPrediction* out) const;
  // The nodes of [t_a, t_b]: node 0 interpolated on segment j_a, nodes 1 .. n - 2 the samples
  // first_inside .. first_inside + n - 3, node n - 1 interpolated on segment j_b.
  struct Nodes {
    int j_a, j_b, first_inside, count;
  };
  Nodes nodes(double t_a, double t_b) const;

  std::vector<double> t_;
  std::vector<Eigen::Vector3d> gyro_;
  std::vector<Eigen::Vector3d> accel_;
  ImuNoise noise_;
};

}  // namespace vic
