// The simulator's analytic trajectory: its derivatives against finite differences (the shared
// harness), the static start, the camera's view of the target, and motion of the size hand-held
// calibration has (rotation about every axis up to ~2 rad/s, translations of ~0.3 m).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>

#include "jacobian_check.hpp"
#include "sim/simulator.hpp"

namespace vic {
namespace {

using Vector1d = Eigen::Matrix<double, 1, 1>;

void expect_derivatives_match(const Trajectory& trajectory, double t0) {
  SCOPED_TRACE("t = " + std::to_string(t0));
  const KinematicState s = trajectory.state(t0);
  const Vector1d x0 = Vector1d::Constant(t0);
  test::expect_jacobian_near([&](const Vector1d& t) -> Eigen::Vector3d { return trajectory.state(t[0]).p_W_B; },
                             x0, s.v_W_B, 1e-6);
  test::expect_jacobian_near([&](const Vector1d& t) -> Eigen::Vector3d { return trajectory.state(t[0]).v_W_B; },
                             x0, s.a_W_B, 1e-6);
  test::expect_jacobian_near([&](const Vector1d& t) -> Eigen::Vector3d { return trajectory.state(t[0]).w_B; },
                             x0, s.dw_B, 1e-6);
  // d/dt Log(R(t0)^T R(t)) at t0 is w_B (R^T dR/dt = [w_B]_x).
  test::expect_jacobian_near_manifold(
      [&](double t) -> Eigen::Matrix3d { return trajectory.state(t).R_W_B; }, t0,
      [](double t, const Eigen::VectorXd& d) { return t + d[0]; }, s.w_B, 1e-6, {}, test::So3MinusRight());
}

TEST(SimTrajectory, AnalyticDerivativesMatchFiniteDifferences) {
  SimConfig config;
  config.static_start_s = 1.0;
  const Trajectory trajectory = sim_trajectory(config);
  for (double t : {1.2, 1.5, 1.93, 2.0 + 1e-3, 3.7, 9.1, 17.45}) expect_derivatives_match(trajectory, t);
  config.static_start_s = 0.0;
  config.trajectory.ramp_s = 0.0;
  const Trajectory no_ramp = sim_trajectory(config);
  for (double t : {0.1, 5.55}) expect_derivatives_match(no_ramp, t);
}

TEST(SimTrajectory, PoseAndCameraPoseAgreeWithState) {
  const SimConfig config;
  const Trajectory trajectory = sim_trajectory(config);
  for (double t : {0.0, 0.4, 3.3, 11.0}) {
    const KinematicState s = trajectory.state(t);
    const Eigen::Matrix4d T_W_B = trajectory.T_W_B(t);
    EXPECT_LT((T_W_B.block(0, 0, 3, 3) - s.R_W_B).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_LT((T_W_B.block(0, 3, 3, 1) - s.p_W_B).cwiseAbs().maxCoeff(), 1e-15);
    // T_W_C = T_W_B T_cam_imu^-1, computed by its own formula.
    const Eigen::Matrix4d T_W_C_expected = T_W_B * config.T_cam_imu.inverse();
    EXPECT_LT((trajectory.T_W_C(t) - T_W_C_expected).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(SimTrajectory, StaticStartHoldsStillThenRampsIn) {
  SimConfig config;
  config.static_start_s = 2.0;
  const Trajectory trajectory = sim_trajectory(config);
  const KinematicState rest = trajectory.state(0.0);
  for (double t : {0.5, 1.0, 2.0}) {
    const KinematicState s = trajectory.state(t);
    EXPECT_EQ(s.R_W_B, rest.R_W_B);
    EXPECT_EQ(s.p_W_B, rest.p_W_B);
    EXPECT_EQ(s.v_W_B, Eigen::Vector3d::Zero());
    EXPECT_EQ(s.a_W_B, Eigen::Vector3d::Zero());
    EXPECT_EQ(s.w_B, Eigen::Vector3d::Zero());
  }
  EXPECT_GT(trajectory.state(2.5).w_B.norm(), 1e-3);
  EXPECT_GT(trajectory.state(4.0).w_B.norm(), 0.1);

  config.trajectory.type = TrajectoryType::kStatic;
  const Trajectory fixed = sim_trajectory(config);
  EXPECT_EQ(fixed.state(7.0).p_W_B, fixed.state(0.0).p_W_B);
  EXPECT_EQ(fixed.state(7.0).w_B, Eigen::Vector3d::Zero());
}

TEST(SimTrajectory, CameraFacesTheTargetFromItsFront) {
  SimConfig config;
  config.target_tilt_rad = 0.1;
  config.target_roll_rad = M_PI;  // hung upside down, as in EuRoC: the camera stays upright
  const Eigen::Matrix4d T_W_T = sim_T_world_target(config);
  const Eigen::Matrix3d R_W_T = T_W_T.topLeftCorner<3, 3>();
  EXPECT_NEAR(R_W_T.determinant(), 1.0, 1e-12);
  // Tilt > 0 faces the target up; T's origin is W's origin.
  EXPECT_NEAR(R_W_T.col(2).z(), std::sin(0.1), 1e-12);
  EXPECT_EQ(T_W_T.block(0, 3, 3, 1), Eigen::Vector3d::Zero());
  const Trajectory trajectory = sim_trajectory(config);
  const Eigen::Vector3d centre_W = R_W_T * Eigen::Vector3d(0.33, 0.33, 0.0);  // the 6x6 grid's centre
  for (double t = 0.0; t < 20.0; t += 0.25) {
    const Eigen::Matrix4d T_W_C = trajectory.T_W_C(t);
    const Eigen::Vector3d p_C = T_W_C.topLeftCorner<3, 3>().transpose() * (centre_W - T_W_C.topRightCorner<3, 1>());
    // In front, near the optical axis, at about the standoff distance.
    EXPECT_GT(p_C.z(), 0.8);
    EXPECT_LT(p_C.z(), 1.2);
    EXPECT_LT(p_C.head<2>().norm() / p_C.z(), 0.2);
    // On the printed side of the target.
    EXPECT_GT((R_W_T.transpose() * T_W_C.topRightCorner<3, 1>()).z(), 0.5);
    // Upright: the camera's y (down) points down in W.
    EXPECT_LT(T_W_C.col(1).z(), 0.0);
  }
}

TEST(SimTrajectory, DefaultMotionIsHandHeldCalibrationMotion) {
  const SimConfig config;
  const Trajectory trajectory = sim_trajectory(config);
  Eigen::Vector3d max_rate = Eigen::Vector3d::Zero(), lo = trajectory.state(0.0).p_W_B, hi = lo;
  double max_norm = 0.0, max_accel = 0.0;
  for (double t = 0.0; t <= config.duration_s; t += 0.005) {
    const KinematicState s = trajectory.state(t);
    max_rate = max_rate.cwiseMax(s.w_B.cwiseAbs());
    max_norm = std::max(max_norm, s.w_B.norm());
    max_accel = std::max(max_accel, s.a_W_B.norm());
    lo = lo.cwiseMin(s.p_W_B);
    hi = hi.cwiseMax(s.p_W_B);
  }
  EXPECT_GT(max_rate.minCoeff(), 0.7);  // every body axis is excited
  EXPECT_LT(max_norm, 2.5);
  EXPECT_GT(max_norm, 1.0);
  EXPECT_GT(max_accel, 1.5);
  EXPECT_LT(max_accel, 10.0);
  const Eigen::Vector3d extent = hi - lo;
  EXPECT_GT(extent.maxCoeff(), 0.4);
  EXPECT_LT(extent.maxCoeff(), 1.2);
}

}  // namespace
}  // namespace vic
