#include "sim/trajectory.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace vic {
namespace {

// The envelope e(t) and its first two derivatives (see trajectory.hpp).
struct Envelope {
  double e = 0.0, de = 0.0, dde = 0.0;
};

Envelope envelope(double tau, double ramp_s) {
  Envelope env;
  if (tau <= 0.0) return env;
  if (ramp_s <= 0.0 || tau >= ramp_s) {
    env.e = 1.0;
    return env;
  }
  const double x = tau / ramp_s;
  const double x2 = x * x, y = 1.0 - x;
  env.e = x2 * x2 * (35.0 - 84.0 * x + 70.0 * x2 - 20.0 * x2 * x);
  env.de = 140.0 * x2 * x * y * y * y / ramp_s;
  env.dde = 420.0 * x2 * y * y * (1.0 - 2.0 * x) / (ramp_s * ramp_s);
  return env;
}

// y = e A sin(w tau + phase) per component, with dy and ddy.
void modulated_sine(const Envelope& env, double tau, const Eigen::Vector3d& amplitude,
                    const Eigen::Vector3d& frequency_hz, const Eigen::Vector3d& phase,
                    Eigen::Vector3d* y, Eigen::Vector3d* dy, Eigen::Vector3d* ddy) {
  for (int i = 0; i < 3; ++i) {
    const double w = 2.0 * M_PI * frequency_hz[i];
    const double s = amplitude[i] * std::sin(w * tau + phase[i]);
    const double ds = amplitude[i] * w * std::cos(w * tau + phase[i]);
    const double dds = -w * w * s;
    (*y)[i] = env.e * s;
    if (dy) (*dy)[i] = env.de * s + env.e * ds;
    if (ddy) (*ddy)[i] = env.dde * s + 2.0 * env.de * ds + env.e * dds;
  }
}

Eigen::Matrix4d make_transform(const Eigen::Matrix3d& R, const Eigen::Vector3d& p) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = R;
  T.topRightCorner<3, 1>() = p;
  return T;
}

}  // namespace

Trajectory::Trajectory(const TrajectoryConfig& config, double static_start_s, const Eigen::Matrix3d& R_W_V,
                       const Eigen::Vector3d& p_W_look, const Eigen::Matrix4d& T_cam_imu)
    : config_(config),
      static_start_s_(static_start_s),
      R_W_V_(R_W_V),
      p_W_look_(p_W_look),
      T_cam_imu_(T_cam_imu),
      R_cam_imu_(T_cam_imu.topLeftCorner<3, 3>()),
      r_C_(T_cam_imu.topRightCorner<3, 1>() - config.standoff_m * Eigen::Vector3d::UnitZ()) {}

Trajectory::Signals Trajectory::signals(double t, bool derivatives) const {
  Signals s;
  if (config_.type == TrajectoryType::kStatic) {
    s.theta.setZero(), s.theta_rate.setZero(), s.theta_accel.setZero();
    s.offset.setZero(), s.offset_rate.setZero(), s.offset_accel.setZero();
    return s;
  }
  const double tau = t - static_start_s_;
  const Envelope env = envelope(tau, config_.ramp_s);
  modulated_sine(env, tau, config_.rotation_amplitude_rad, config_.rotation_frequency_hz,
                 config_.rotation_phase_rad, &s.theta, derivatives ? &s.theta_rate : nullptr,
                 derivatives ? &s.theta_accel : nullptr);
  modulated_sine(env, tau, config_.position_amplitude_m, config_.position_frequency_hz,
                 config_.position_phase_rad, &s.offset, derivatives ? &s.offset_rate : nullptr,
                 derivatives ? &s.offset_accel : nullptr);
  return s;
}

Eigen::Matrix3d Trajectory::R_V_C(const Eigen::Vector3d& theta) const {
  // Ry(pan) Rx(tilt) Rz(roll)
  return (Eigen::AngleAxisd(theta.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(theta.x(), Eigen::Vector3d::UnitX()) *
          Eigen::AngleAxisd(theta.z(), Eigen::Vector3d::UnitZ()))
      .toRotationMatrix();
}

void Trajectory::pose(double t, Eigen::Matrix3d* R_W_B, Eigen::Vector3d* p_W_B) const {
  const Signals s = signals(t, false);
  const Eigen::Matrix3d R_W_C = R_W_V_ * R_V_C(s.theta);
  *R_W_B = R_W_C * R_cam_imu_;
  *p_W_B = p_W_look_ + R_W_V_ * s.offset + R_W_C * r_C_;
}

KinematicState Trajectory::state(double t) const {
  const Signals s = signals(t, true);
  const double tilt = s.theta.x(), pan_rate = s.theta_rate.y(), tilt_rate = s.theta_rate.x(),
               roll_rate = s.theta_rate.z();
  const Eigen::Matrix3d R_x = Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Matrix3d R_z = Eigen::AngleAxisd(s.theta.z(), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d R_VC = Eigen::AngleAxisd(s.theta.y(), Eigen::Vector3d::UnitY()).toRotationMatrix() * R_x * R_z;

  // Body rate of R_V_C = Ry(a) Rx(b) Rz(c):  w_C = Rz^T (Rx^T e_y a' + e_x b') + e_z c'.
  const Eigen::Vector3d e_y_in_x = R_x.transpose() * Eigen::Vector3d::UnitY();  // Rx^T e_y
  const Eigen::Vector3d m = e_y_in_x * pan_rate + Eigen::Vector3d::UnitX() * tilt_rate;
  const Eigen::Vector3d Rz_t_m = R_z.transpose() * m;
  const Eigen::Vector3d w_C = Rz_t_m + Eigen::Vector3d::UnitZ() * roll_rate;
  // Its derivative, with d(Rx^T)/dt = -[b' e_x]_x Rx^T and d(Rz^T)/dt = -[c' e_z]_x Rz^T.
  const Eigen::Vector3d dm = e_y_in_x * s.theta_accel.y() -
                             tilt_rate * pan_rate * Eigen::Vector3d::UnitX().cross(e_y_in_x) +
                             Eigen::Vector3d::UnitX() * s.theta_accel.x();
  const Eigen::Vector3d dw_C = -roll_rate * Eigen::Vector3d::UnitZ().cross(Rz_t_m) + R_z.transpose() * dm +
                               Eigen::Vector3d::UnitZ() * s.theta_accel.z();

  KinematicState state;
  const Eigen::Matrix3d R_W_C = R_W_V_ * R_VC;
  state.R_W_B = R_W_C * R_cam_imu_;
  // p_W_B = p_look + R_W_V (dp_V + R_V_C r_C), r_C constant:
  //   d/dt (R_V_C r_C) = R_V_C (w_C x r_C),  d2/dt2 = R_V_C (dw_C x r_C + w_C x (w_C x r_C)).
  const Eigen::Vector3d w_x_r = w_C.cross(r_C_);
  state.p_W_B = p_W_look_ + R_W_V_ * s.offset + R_W_C * r_C_;
  state.v_W_B = R_W_V_ * s.offset_rate + R_W_C * w_x_r;
  state.a_W_B = R_W_V_ * s.offset_accel + R_W_C * (dw_C.cross(r_C_) + w_C.cross(w_x_r));
  // B is rigidly attached to C: w_B = R_B_C w_C with R_B_C = R_cam_imu^T.
  state.w_B = R_cam_imu_.transpose() * w_C;
  state.dw_B = R_cam_imu_.transpose() * dw_C;
  return state;
}

Eigen::Matrix4d Trajectory::T_W_B(double t) const {
  Eigen::Matrix3d R;
  Eigen::Vector3d p;
  pose(t, &R, &p);
  return make_transform(R, p);
}

Eigen::Matrix4d Trajectory::T_W_C(double t) const {
  const Signals s = signals(t, false);
  const Eigen::Matrix3d R_VC = R_V_C(s.theta);
  return make_transform(R_W_V_ * R_VC, p_W_look_ + R_W_V_ * (s.offset - config_.standoff_m * R_VC.col(2)));
}

}  // namespace vic
