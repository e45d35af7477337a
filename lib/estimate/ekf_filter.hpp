// The EKF of the ekf-pem backend (Hol, Schon & Gustafsson 2010, Sec. 3): the IMU as input, time
// updates at the IMU rate, a measurement update with every corner of a frame, and the one-step-ahead
// predictions of the corners as the predictor (eq. 24) whose normalised innovations (eq. 29) the
// prediction-error criterion (eq. 30) minimises.
//
// Navigation frame n = the target frame T (its gravity g_T is a parameter, Hol's g^n). State
// (eq. 20): x = (p_T_B, v_T_B, R_T_B) (Hol's b^n, b'^n, q^bn), error state dx = (dp, dv, dtheta) in
// R^9 with the attitude error on the left, in T: R_T_B = Exp(dtheta) R^_T_B.
//
// Parameters theta (eq. 21 and the extensions of conventions.md): R_C_B (Hol's phi^cb), p_B_C
// (Hol's c^b, the camera's position in B), the gyro and accelerometer biases (constant, as in Hol),
// g_T, the time shift (t_imu = t_cam + timeshift) and the IMU intrinsics S_g, T_g, S_a.
//
// Time update (eq. 15, 17, 22) over each step [t_a, t_b] between IMU nodes and frame instants, with
// the input u at the step's midpoint (linearly interpolated between nodes; the midpoint makes the
// discretisation second order and centres it in time, so the time shift is not biased by half a
// sample period as a zero-order hold would be). The nodes are the samples refined with a node
// midway between neighbours by the cubic through the four nearest (estimate/imu_integration.hpp),
// which cuts the discretisation error ~8x (at 100 Hz from 0.75 mm of lever arm to 0.1 mm on
// noise-free data):
//   f_B = S_a^-1 (u_a - b_a),   w_B = S_g^-1 (u_w - T_g f_B - b_g)         (eq. 17 with the IMU model)
//   R_half = R Exp(h w_B / 2),  f_T = R_half f_B,  a_T = f_T + g_T
//   p' = p + h v + h^2 a_T / 2,   v' = v + h a_T,   R' = R_half Exp(h w_B / 2)      (eq. 15)
//   F = [I  hI  -h^2/2 [f_T]x;  0  I  -h [f_T]x;  0  0  I],   P' = F P F^T + Q      (eq. 22b)
// with Q the white gyro / accelerometer noise of imu.yaml's densities q (continuous time):
//   Q_pp = q_a h^3 / 3,  Q_pv = q_a h^2 / 2,  Q_vv = q_a h,  Q_thth = q_g h.
//
// Measurement update (eq. 14, 18, 23) at a frame's instant t_cam + timeshift on the IMU clock: the
// corner k predicted at p_C = R_C_B (R_T_B^T (p_T,k - p_T_B) - p_B_C) (eq. 18) through the camera
// model (any model of lib/models, the Scaramuzza polynomial model of eq. 10-13 included), with
// R = sigma_px^2 I. The rows are processed one at a time as scalar updates, all linearised at the
// prior x^_t|t-1 (so the result equals the batch update eq. 23): row i has innovation
// e_i = y_i - h_i(x^_t|t-1) - H_i dx_(i-1), variance s_i = H_i P_(i-1) H_i^T + sigma_px^2, and
// e_i / sqrt(s_i) is row i of L^-1 eps_t with S_t = L L^T, a valid S_t^-1/2 of eq. 29. The 250 x 250
// S_t is never formed. The accumulated dx is applied to the nominal state at the frame's end.
//
// The initial state is frame 0's camera-only pose mapped through theta (R_T_B = R_T_C R_C_B,
// p_T_B = p_T_C - R_T_B p_B_C), its velocity the derivative of the quadratic through the body
// positions of frames 0, 1, 2; P_0 = diag(kInitSigmaPosition^2, kInitSigmaVelocity^2,
// kInitSigmaAttitude^2).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "models/camera.hpp"
#include "models/dataset.hpp"
#include "models/imu_model.hpp"

namespace vic {

constexpr double kInitSigmaPosition = 5e-3;  // m
constexpr double kInitSigmaVelocity = 5e-2;  // m/s
constexpr double kInitSigmaAttitude = 5e-3;  // rad

using Vector9d = Eigen::Matrix<double, 9, 1>;
using Matrix9d = Eigen::Matrix<double, 9, 9>;
using Matrix29d = Eigen::Matrix<double, 2, 9>;

struct EkfState {
  Eigen::Vector3d p_T_B = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_T_B = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_T_B = Eigen::Matrix3d::Identity();
};

// Hol 2010 eq. 21 plus the time shift and the IMU intrinsics.
struct EkfTheta {
  Eigen::Matrix3d R_C_B = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_B_C = Eigen::Vector3d::Zero();
  Eigen::Vector3d b_g = Eigen::Vector3d::Zero();
  Eigen::Vector3d b_a = Eigen::Vector3d::Zero();
  Eigen::Vector3d g_T = Eigen::Vector3d(0.0, 0.0, -9.81);
  double timeshift = 0.0;  // s, t_imu = t_cam + timeshift
  ImuIntrinsics imu;
};

// Where each estimated group of theta sits in a perturbation d (-1: not estimated), and how d moves
// theta (ekf_apply_step): R_C_B Exp(d), and p_B_C, b_g, b_a, g_T, the time shift, S_g's lower
// triangle (row by row: (0,0) (1,0) (1,1) (2,0) (2,1) (2,2)), T_g and S_a (row-major) plus d.
struct EkfLayout {
  int rotation = -1, translation = -1, gyro_bias = -1, accel_bias = -1, gravity = -1, timeshift = -1;
  int S_g = -1, T_g = -1, S_a = -1;  // 6, 9, 9 entries
  int dim = 0;
  int add(int n) {
    const int o = dim;
    dim += n;
    return o;
  }
};

// The (row, col) of S_g's lower-triangle entry i.
void ekf_lower_entry(int i, int* r, int* c);
EkfTheta ekf_apply_step(const EkfTheta& theta, const EkfLayout& L, const Eigen::VectorXd& d);

// Hol 2010 eq. 14 and 18: the pixel of target point p_T from state x, and H = d uv / d dx (2 x 9,
// its velocity block zero). Returns false when p_C lies outside the camera model's domain.
bool ekf_predict_corner(const CameraModel& camera, const EkfState& x, const Eigen::Matrix3d& R_C_B,
                        const Eigen::Vector3d& p_B_C, const Eigen::Vector3d& p_T, Eigen::Vector2d* uv,
                        Matrix29d* H);

// One step of the time update (the equations above), F and Q included; F and Q may be null.
void ekf_time_step(const EkfTheta& theta, const Eigen::Vector3d& u_w, const Eigen::Vector3d& u_a, double h,
                   double q_g, double q_a, EkfState* x, Matrix9d* F, Matrix9d* Q);

// Hol 2010 eq. 22b, P' = F P F^T + Q, for the F of ekf_time_step (its block structure used).
void ekf_propagate_covariance(const Matrix9d& F, const Matrix9d& Q, Matrix9d* P);

// A frame for the filter: its stamp and corners, and its camera-only pose (for the initial state).
struct EkfFrame {
  double t_cam = 0.0;  // s from the IMU's t0, camera clock
  std::vector<Observation> observations;
  Eigen::Matrix3d R_T_C = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_T_C = Eigen::Vector3d::Zero();
};

// What a run reports besides the normalised innovations.
struct EkfRunInfo {
  int rejected_corners = 0;  // outside the camera model's domain at the prediction (rows set to 0)
  double sum_sq_px = 0.0;    // sum of the squared pixel innovations (prior, per row)
};

class EkfPredictor {
 public:
  // samples: strictly increasing; times in seconds from t0_ns. frames: increasing t_cam, at least 3.
  EkfPredictor(const CameraModel& camera, const std::vector<ImuSample>& samples, int64_t t0_ns,
               const ImuNoise& noise, std::vector<EkfFrame> frames, double sigma_px);

  int num_frames() const { return static_cast<int>(frames_.size()); }
  // Rows (2 per corner) of frames [0, k): row_offset(num_frames()) is the total.
  int row_offset(int k) const { return row_offset_[k]; }
  const EkfFrame& frame(int k) const { return frames_[k]; }
  double t_first() const { return t_.front(); }
  double t_last() const { return t_.back(); }

  // Runs the filter with theta over frames [0, frame_end) and writes their normalised innovations
  // (eq. 29) to eps[0, row_offset(frame_end)). Returns false when a frame instant leaves the IMU's
  // span or the filter breaks down (a non-positive innovation variance).
  // log_s, when not null, receives ln s_i (s_i: row i's innovation variance, px^2) in eps's layout.
  bool run(const EkfTheta& theta, int frame_end, double* eps, EkfRunInfo* info = nullptr,
           double* log_s = nullptr) const;

  // run() with the Jacobian J = D_theta eps (row_offset(frame_end) x L.dim) by sensitivity
  // propagation (estimate/ekf_sensitivity.cpp): the filter recursion differentiated alongside the
  // filter. eps equals run()'s bit for bit.
  bool run_sensitivity(const EkfTheta& theta, const EkfLayout& L, int frame_end, double* eps, Eigen::MatrixXd* J,
                       EkfRunInfo* info = nullptr) const;

  // The initial state of a run with theta (see the header comment).
  EkfState initial_state(const EkfTheta& theta) const;

 private:
  // Time update from t_a to t_b (t_a <= t_b, inside the IMU's span); *segment: a search hint.
  void propagate(const EkfTheta& theta, double t_a, double t_b, int* segment, EkfState* x, Matrix9d* P) const;

  const CameraModel& camera_;
  std::vector<double> t_;
  std::vector<Eigen::Vector3d> gyro_, accel_;
  double q_g_, q_a_;
  std::vector<EkfFrame> frames_;
  std::vector<int> row_offset_;
  double sigma_px_;
};

}  // namespace vic
