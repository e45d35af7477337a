// The initial parameters of the ekf-pem backend (Hol 2010 Sec. 4.2 and Algorithm 1 step 4).
//
// Algorithm 2 (initial orientation from static poses): while the sensor unit rests, the
// accelerometer measures gravity only, g_B = -u_a, and the camera-only pose of the target gives the
// same vector in C, g_C = R_C_T g_T with g_T = (0, 0, -g) for a level target. Theorem 1 (Horn's
// quaternion eigenvector, math/horn.hpp) on the pairs (g_C,k, g_B,k) gives R_C_B; eq. 35 gives the
// Jacobians of its quaternion w.r.t. each vector, and from them the rotation's covariance.
// A static pose is a run of frames whose IMU window of +-kStaticHalfWindowS shows rest (every gyro
// sample within kStaticGyroSpread rad/s and every accelerometer sample within kStaticAccelSpread
// m/s^2 of the window's mean). Algorithm 2 needs at least two static poses with different verticals
// and a level target: it is used when Theorem 1 determines the rotation and its residual RMS
// (per pair) is below kLevelTargetResidual m/s^2 (a tilted target leaves inconsistent pairs).
// Otherwise the rotation comes from the rate alignment of the batch-ml initialisation
// (estimate/init.hpp estimate_rotation), which also gives a gyro bias.
//
// The remaining parameters (Algorithm 1 step 4): p_B_C = 0, b_a = 0; b_g from the static poses'
// mean gyro (Algorithm 2) or from the rate alignment; the time shift from init.hpp's correlation
// (when estimated); g_T = -mean over the frames of R_T_C R_C_B u_a (the mean acceleration of a
// trajectory that returns to rest is ~0; for a level target and rest this is Hol's g_0^n).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "estimate/ekf_filter.hpp"
#include "math/horn.hpp"
#include "models/dataset.hpp"

namespace vic {

constexpr double kStaticHalfWindowS = 0.25;
constexpr double kStaticGyroSpread = 0.02;   // rad/s
constexpr double kStaticAccelSpread = 0.25;  // m/s^2
constexpr double kLevelTargetResidual = 0.15;  // m/s^2

// Hol 2010 Theorem 1 with the Jacobians of eq. 35: q_a_b (w >= 0) from pairs v_a,i = R_a_b v_b,i,
// and D_va[i] = d q_a_b / d v_a,i, D_vb[i] = d q_a_b / d v_b,i (4 x 3 each). Throws as horn_rotation.
using Matrix43d = Eigen::Matrix<double, 4, 3>;
HornResult theorem1_with_jacobians(const Eigen::Matrix3Xd& v_a, const Eigen::Matrix3Xd& v_b,
                                   std::vector<Matrix43d>* D_va, std::vector<Matrix43d>* D_vb);

struct StaticPose {
  int frame = 0;                                       // the run's middle frame
  Eigen::Matrix3d R_T_C = Eigen::Matrix3d::Identity();  // its camera-only attitude
  Eigen::Vector3d u_a = Eigen::Vector3d::Zero();        // mean accelerometer over the run's windows
  Eigen::Vector3d u_w = Eigen::Vector3d::Zero();        // mean gyro over them
  int samples = 0;
};

// Runs of consecutive static frames (t on the IMU clock = t_cam + timeshift).
std::vector<StaticPose> find_static_poses(const std::vector<ImuSample>& imu, int64_t t0_ns,
                                          const std::vector<EkfFrame>& frames, double timeshift);

struct GravityRotation {
  Eigen::Matrix3d R_C_B = Eigen::Matrix3d::Identity();
  // Covariance of d in R_C_B = R^ Exp(d) from eq. 35 and the accelerometer noise (per sample
  // variance accel_var) averaged over each pose's samples.
  Eigen::Matrix3d cov_rotation = Eigen::Matrix3d::Zero();
  double residual_rms = 0.0;  // m/s^2 per pair
};

// Algorithm 2 step 4 with g_T (the level target's (0, 0, -g)). Throws vic::Error(NOT_OBSERVABLE)
// with fewer than two poses or parallel verticals.
GravityRotation algorithm2_rotation(const std::vector<StaticPose>& poses, const Eigen::Vector3d& g_T,
                                    double accel_var);

struct EkfInitialGuess {
  EkfTheta theta;
  std::string rotation_method;  // "algorithm-2" or "rate-alignment"
  int static_poses = 0;
  Eigen::Matrix3d cov_rotation = Eigen::Matrix3d::Zero();  // Algorithm 2's (zero for the rate alignment)
};

// frames: with camera-only poses, increasing t_cam. timeshift: the value to use when it is not
// estimated (estimate_timeshift false). Throws vic::Error(NOT_OBSERVABLE) from the rate alignment.
EkfInitialGuess ekf_initial_guess(const std::vector<ImuSample>& imu, int64_t t0_ns, const ImuNoise& noise,
                                  const std::vector<EkfFrame>& frames, bool estimate_timeshift, double timeshift,
                                  double gravity);

}  // namespace vic
