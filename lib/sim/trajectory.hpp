// Smooth analytic trajectories of the sensor unit in front of the calibration target, evaluable at
// any time with analytic derivatives (the simulator, the renderer and the estimators' tests use it).
//
// The motion is that of hand-held calibration (EuRoC imu_april style): the camera C keeps looking at
// a point p_look (the target's centre) from about `standoff_m` while it swings about all three of
// its axes, so that the target stays in view and the body translates by standoff x angle (~0.3 m):
//   R_W_C(t) = R_W_V Ry(pan) Rx(tilt) Rz(roll),   (tilt, pan, roll) = theta(t) about C's x, y, z
//   p_W_C(t) = p_look + R_W_V dp_V(t) - standoff R_W_C(t) e_z
// with V the camera's rest orientation (z toward p_look) and dp_V a small translation in V. Each
// component of theta and dp_V is e(t) A sin(2 pi f (t - t_s) + phase): t_s the end of the static
// start, e(t) a C^3 envelope (0 before t_s, the smoothstep 35x^4 - 84x^5 + 70x^6 - 20x^7 of
// x = (t - t_s) / ramp_s over the ramp, then 1). The body B (IMU) rides along: T_W_B = T_W_C T_cam_imu.
// Time t is in seconds on the IMU clock, 0 at the first IMU sample.
#pragma once

#include <Eigen/Core>

namespace vic {

enum class TrajectoryType { kSinusoid, kStatic };

struct TrajectoryConfig {
  TrajectoryType type = TrajectoryType::kSinusoid;
  double standoff_m = 1.0;  // distance from the camera to p_look along the optical axis
  double ramp_s = 1.0;      // the envelope's rise time after the static start
  // About the camera's x (tilt), y (pan) and z (roll, the optical axis).
  Eigen::Vector3d rotation_amplitude_rad{0.30, 0.35, 0.50};
  Eigen::Vector3d rotation_frequency_hz{0.55, 0.45, 0.40};
  Eigen::Vector3d rotation_phase_rad{0.0, 1.0, 2.0};
  // Along the rest orientation V's x (right), y (down) and z (toward the target).
  Eigen::Vector3d position_amplitude_m{0.08, 0.06, 0.10};
  Eigen::Vector3d position_frequency_hz{0.70, 0.80, 0.30};
  Eigen::Vector3d position_phase_rad{0.5, 1.5, 2.5};
};

// The body's kinematics at one instant.
struct KinematicState {
  Eigen::Matrix3d R_W_B;
  Eigen::Vector3d p_W_B;
  Eigen::Vector3d v_W_B;   // d p_W_B / dt
  Eigen::Vector3d a_W_B;   // d v_W_B / dt (the kinematic acceleration, gravity not included)
  Eigen::Vector3d w_B;     // angular rate of B w.r.t. W, in B: R_W_B^T dR_W_B/dt = [w_B]_x
  Eigen::Vector3d dw_B;    // d w_B / dt
};

class Trajectory {
 public:
  // R_W_V: the camera's rest orientation (its z axis toward p_W_look); static_start_s: t_s.
  Trajectory(const TrajectoryConfig& config, double static_start_s, const Eigen::Matrix3d& R_W_V,
             const Eigen::Vector3d& p_W_look, const Eigen::Matrix4d& T_cam_imu);

  KinematicState state(double t) const;
  // The body's pose (cheaper than state()).
  void pose(double t, Eigen::Matrix3d* R_W_B, Eigen::Vector3d* p_W_B) const;
  Eigen::Matrix4d T_W_B(double t) const;
  Eigen::Matrix4d T_W_C(double t) const;

  const Eigen::Matrix4d& T_cam_imu() const { return T_cam_imu_; }
  double static_start_s() const { return static_start_s_; }

 private:
  // theta (tilt, pan, roll) and dp_V with their first and second time derivatives.
  struct Signals {
    Eigen::Vector3d theta, theta_rate, theta_accel;
    Eigen::Vector3d offset, offset_rate, offset_accel;  // dp_V and its derivatives
  };
  Signals signals(double t, bool derivatives) const;
  Eigen::Matrix3d R_V_C(const Eigen::Vector3d& theta) const;

  TrajectoryConfig config_;
  double static_start_s_;
  Eigen::Matrix3d R_W_V_;
  Eigen::Vector3d p_W_look_;
  Eigen::Matrix4d T_cam_imu_;
  Eigen::Matrix3d R_cam_imu_;
  Eigen::Vector3d r_C_;  // t_cam_imu - standoff e_z: p_W_B = p_look + R_W_V (dp_V + R_V_C r_C)
};

}  // namespace vic
