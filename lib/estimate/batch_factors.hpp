// The two kinds of error terms of the batch-ml estimator (Nikolic 2016 eq. 19) with their
// Jacobians, and the estimate they are evaluated at.
//
// Frames: the navigation frame is the target frame T (imu_integration.hpp); the frame states are
// NavState; the parameters are BatchParameters with the perturbations of parameter_groups.hpp.
#pragma once

#include <Eigen/Core>

#include "estimate/batch_system.hpp"
#include "estimate/imu_integration.hpp"
#include "estimate/parameter_groups.hpp"
#include "models/camera.hpp"
#include "models/imu_model.hpp"

namespace vic {

// A full parameter step (parameter_groups.hpp order; ParamLayout::full_dim() entries).
using VectorFullParams = Eigen::VectorXd;
// The inertial terms' parameters: gravity_direction .. accel_misalignment, contiguous in the full
// vector.
constexpr int kInertialFirstParam = 6;
constexpr int kInertialParams = 2 + kImuParamDim;
static_assert(kInertialFirstParam == kParamGroupOffset[static_cast<int>(ParamGroup::kGravityDirection)], "");
static_assert(kInertialFirstParam + kInertialParams == kParamGroupOffset[static_cast<int>(ParamGroup::kLineDelay)], "");

struct BatchParameters {
  Eigen::Matrix3d R_C_B = Eigen::Matrix3d::Identity();  // R_cam_imu
  Eigen::Vector3d p_B_C = Eigen::Vector3d::Zero();      // p_imu_cam
  Eigen::Matrix3d R_T_W = Eigen::Matrix3d::Identity();  // the target's orientation; its yaw is fixed
  double timeshift = 0.0;                               // timeshift_cam_imu (s)
  ImuIntrinsics imu;
  double gravity = 9.81;                                // |g| (m/s^2), g_W = (0, 0, -gravity)
  double line_delay = 0.0;                              // s/row
  Eigen::VectorXd camera_params;                        // the camera model's parameter vector

  Eigen::Vector3d g_T() const;
  // d g_T / d(d_x, d_y) for g_T = R_T_W Exp((d_x, d_y, 0)) g_W.
  Eigen::Matrix<double, 3, 2> d_gT_d_tilt() const;
};

// x <- x [+] d with the error state of imu_integration.hpp (attitude on the left).
void apply_state_step(const Vector15d& d, NavState* x);
// p <- p [+] d for a full parameter step (parameter_groups.hpp order and perturbations; d has
// kFixedParamDim + p->camera_params.size() entries).
void apply_parameter_step(const VectorFullParams& d, BatchParameters* p);
// The current value of a group (for score tests): the matrix entries of the IMU groups, timeshift,
// line_delay, camera_params; zero for the groups whose values are rotations (their perturbation
// origin) and p_imu_cam for extrinsic_translation.
Eigen::VectorXd parameter_group_value(const BatchParameters& p, ParamGroup g);

// One target corner (Nikolic 2016 eq. 5c):
//   e = project(p_C) - uv,   p_C = R_C_B (R_T_B^T (p_T - p_T_B) - p_B_C).
// J_state = d e / d(dtheta, dp) of the frame's state, J_extrinsic = d e / d(d, p_B_C) with
// R_C_B = R^_C_B Exp(d). Returns false when p_C is outside the camera model's domain.
bool visual_residual(const CameraModel& camera, const NavState& x, const Eigen::Matrix3d& R_C_B,
                     const Eigen::Vector3d& p_B_C, const Eigen::Vector3d& p_T, const Eigen::Vector2d& uv,
                     Eigen::Vector2d* e, Eigen::Matrix<double, 2, 6>* J_state,
                     Eigen::Matrix<double, 2, 6>* J_extrinsic);

// The same corner's Jacobians factored for accumulation over a frame: J = [J_state, J_extrinsic] =
// G T with the per-corner G = [A, A [q_B]_x] (2 x 6; A = d_uv_d_pC R_C_B, q_B = p_B - p_B_C) and the
// per-frame T of visual_frame_map:
//   J_state = ((A [p_B_C]_x + A [q_B]_x) R_B_T, -A R_B_T),   J_extrinsic = (-A [q_B]_x, -A)
// (from R_B_T [d]_x = [R_B_T d]_x R_B_T), so that a frame's information is T^T (sum G^T G) T.
bool visual_residual_factored(const CameraModel& camera, const Eigen::Matrix3d& R_B_T, const Eigen::Vector3d& p_T_B,
                              const Eigen::Matrix3d& R_C_B, const Eigen::Vector3d& p_B_C, const Eigen::Vector3d& p_T,
                              const Eigen::Vector2d& uv, Eigen::Vector2d* e, Eigen::Matrix<double, 2, 6>* G);
Eigen::Matrix<double, 6, 12> visual_frame_map(const Eigen::Matrix3d& R_B_T, const Eigen::Vector3d& p_B_C);

// One target corner with a rolling shutter and the camera's intrinsics (the general form of
// visual_residual): the corner at measured row v is exposed dt = (v - H/2) line_delay after the
// frame's stamp, when the body pose is the frame's moved on at its rate (conventions.md; the
// acceleration over dt, second order, is neglected):
//   R_T_B(dt) = R_T_B Exp(w_B dt),  p_T_B(dt) = p_T_B + v_T_B dt,
//   e = project(R_C_B (R_T_B(dt)^T (p_T - p_T_B(dt)) - p_B_C); camera_params) - uv.
// w_B is the body rate at the frame (ImuIntegrator::body_rate), an input re-evaluated at each
// linearisation. Jacobians (2 x 9, 2 x 6, 2 x 1, 2 x n; each optional):
//   J_state w.r.t. (dtheta, dp, dv) of the frame, J_extrinsic w.r.t. (d, p_B_C),
//   J_line_delay = A (-w_B x y - R_B_T(dt) v_T_B) (v - H/2) with y = R_B_T(dt) (p_T - p_T_B(dt)) and
//   A = d uv / d p_C R_C_B (the time shift's derivative, at the corner's time offset),
//   J_camera = d uv / d camera_params.
// `camera` must hold camera_params already. Returns false outside the camera model's domain.
struct VisualJacobians {
  Eigen::Matrix<double, 2, 9> state;
  Eigen::Matrix<double, 2, 6> extrinsic;
  Eigen::Vector2d line_delay;
  Matrix2Xd camera;
};
bool visual_residual_rolling(const CameraModel& camera, const NavState& x, const Eigen::Vector3d& w_B,
                             const Eigen::Matrix3d& R_C_B, const Eigen::Vector3d& p_B_C, double line_delay,
                             const Eigen::Vector3d& p_T, const Eigen::Vector2d& uv, Eigen::Vector2d* e,
                             VisualJacobians* J, bool with_camera);

// The inertial error of one interval (Nikolic 2016 eq. 21), from the prediction of the state of
// frame k from frame k-1:
//   e = (Log(R_k R_pred^T), p_k - p_pred, v_k - v_pred, b_g,k - b_g,k-1, b_a,k - b_a,k-1),
// with the exact Jacobians (the Jacobians of the attitude error's Log included) w.r.t. the error
// states of frames k-1 and k and the parameters: the full vector's entries kInertialFirstParam ..
// + kInertialParams (gravity_direction, timeshift, then the IMU groups in parameter_groups.hpp
// order). The bias rows do not depend on the parameters.
struct InertialJacobians {
  Eigen::Matrix<double, 9, 15> prev;                    // nav rows w.r.t. dx_{k-1}
  Eigen::Matrix<double, 9, 9> cur;                      // nav rows w.r.t. (dtheta, dp, dv)_k
  Eigen::Matrix<double, 9, kInertialParams> params;     // nav rows w.r.t. the inertial parameters
};
void inertial_residual(const NavState& prev, const NavState& cur, const ImuPrediction& pred,
                       const Eigen::Matrix<double, 3, 2>& d_gT_d_tilt, Vector15d* e, InertialJacobians* J);

}  // namespace vic
