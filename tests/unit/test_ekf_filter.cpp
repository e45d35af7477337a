// The EKF of the ekf-pem backend (lib/estimate/ekf_filter): the measurement model's Jacobian (Hol
// 2010 eq. 14, 18) and the time step's F against finite differences, and the sequential scalar
// update against the batch update of eq. 23 with the 2K x 2K innovation covariance.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <vector>

#include "estimate/ekf_filter.hpp"
#include "jacobian_check.hpp"
#include "math/so3.hpp"
#include "models/camera.hpp"
#include "sim/simulator.hpp"

namespace vic {
namespace {

EkfState test_state() {
  EkfState x;
  x.R_T_B = Exp(Eigen::Vector3d(1.9, -0.4, 0.3));
  x.p_T_B = Eigen::Vector3d(0.25, 0.3, 0.9);
  x.v_T_B = Eigen::Vector3d(0.1, -0.2, 0.05);
  return x;
}

// State retraction of the error state (dp, dv, dtheta): R = Exp(dtheta) R^.
EkfState plus(const EkfState& x, const Eigen::VectorXd& d) {
  EkfState y = x;
  y.p_T_B += d.segment<3>(0);
  y.v_T_B += d.segment<3>(3);
  y.R_T_B = Exp(Eigen::Vector3d(d.segment<3>(6))) * x.R_T_B;
  return y;
}

void check_measurement_jacobian(const CameraModel& camera) {
  const EkfState x = test_state();
  const Eigen::Matrix3d R_C_B = Exp(Eigen::Vector3d(0.02, -0.03, 1.57));
  const Eigen::Vector3d p_B_C(-0.02, -0.065, 0.01);
  // A target point in front of the camera: 0.8 m along its axis, off-centre.
  const Eigen::Matrix3d R_T_C = x.R_T_B * R_C_B.transpose();
  const Eigen::Vector3d p_T_C = x.p_T_B + x.R_T_B * p_B_C;
  const Eigen::Vector3d p_T = p_T_C + R_T_C * Eigen::Vector3d(0.12, -0.08, 0.8);
  Eigen::Vector2d uv;
  Matrix29d H;
  ASSERT_TRUE(ekf_predict_corner(camera, x, R_C_B, p_B_C, p_T, &uv, &H));
  test::expect_jacobian_near_manifold(
      [&](const EkfState& s) {
        Eigen::Vector2d y;
        EXPECT_TRUE(ekf_predict_corner(camera, s, R_C_B, p_B_C, p_T, &y, nullptr));
        return y;
      },
      x, plus, Eigen::MatrixXd(H), 1e-5);
}

TEST(EkfFilter, MeasurementJacobianPinhole) {
  const auto camera = make_camera(VIC_CAMERA_PINHOLE_RADTAN, {458.654, 457.296, 367.215, 248.375, -0.2834, 0.07396,
                                                               0.00019, 1.76e-05},
                                  752, 480);
  check_measurement_jacobian(*camera);
}

TEST(EkfFilter, MeasurementJacobianScaramuzza) {
  // Hol 2010 eq. 10-13: a fisheye through the polynomial model.
  const auto camera = make_camera(VIC_CAMERA_SCARAMUZZA, {1.0, 0.0, 1.0, 376.0, 240.0, 250.0, 0.0, -1.6e-3}, 752, 480);
  check_measurement_jacobian(*camera);
}

TEST(EkfFilter, TimeStepTransitionMatchesFiniteDifferences) {
  EkfTheta theta;
  theta.imu.S_a << 1.01, 0.002, -0.001, 0.0, 0.99, 0.003, 0.001, 0.0, 1.02;
  theta.b_a = Eigen::Vector3d(0.05, -0.02, 0.1);
  theta.b_g = Eigen::Vector3d(0.004, -0.003, 0.002);
  const Eigen::Vector3d u_w(0.8, -1.2, 0.5), u_a(1.5, 9.0, -2.0);
  const double h = 0.01;
  EkfState x0 = test_state(), x1 = x0;
  Matrix9d F, Q;
  ekf_time_step(theta, u_w, u_a, h, 1e-8, 4e-6, &x1, &F, &Q);
  // The error-state transition: d(x1 (-) x1^) / d dx0, with the left attitude error.
  test::expect_jacobian_near_manifold(
      [&](const EkfState& s) {
        EkfState y = s;
        ekf_time_step(theta, u_w, u_a, h, 0.0, 0.0, &y, nullptr, nullptr);
        Vector9d d;
        d << y.p_T_B - x1.p_T_B, y.v_T_B - x1.v_T_B, Log(y.R_T_B * x1.R_T_B.transpose());
        return d;
      },
      x0, plus, Eigen::MatrixXd(F), 1e-5);
  EXPECT_NEAR(Q(3, 3), 4e-6 * h, 1e-18);
  EXPECT_NEAR(Q(6, 6), 1e-8 * h, 1e-20);
}

// Frame 0 is updated from the initial state and P_0 without a time update, so its normalised
// innovations must equal L^-1 eps with S = H P_0 H^T + R = L L^T formed explicitly (eq. 23c, 29).
TEST(EkfFilter, SequentialScalarUpdatesEqualTheBatchUpdate) {
  SimConfig c;
  c.seed = 3;
  c.duration_s = 2.0;
  const SimOutput sim = simulate(c);
  const CameraModel& camera = *sim.dataset.cameras[0].model;
  const Eigen::Matrix4d T_cam_imu = sim.truth.cameras[0].T_cam_imu;
  EkfTheta theta;
  theta.R_C_B = T_cam_imu.topLeftCorner<3, 3>();
  theta.p_B_C = -theta.R_C_B.transpose() * T_cam_imu.topRightCorner<3, 1>();
  // Camera poses slightly off the truth, as a camera-only fit gives.
  const Eigen::Matrix4d T_T_W = sim.T_W_T.inverse();
  std::vector<EkfFrame> frames;
  const int64_t t0 = sim.dataset.imu.front().t_ns;
  for (int k = 0; k < 3; ++k) {
    const Frame& fr = sim.dataset.cameras[0].frames[k];
    EkfFrame f;
    f.t_cam = 1e-9 * static_cast<double>(fr.t_ns - t0);
    f.observations = fr.observations;
    const Eigen::Matrix4d T_T_C = T_T_W * sim_trajectory(c).T_W_C(sim_time_s(fr.t_ns));
    f.R_T_C = T_T_C.topLeftCorner<3, 3>() * Exp(Eigen::Vector3d(1e-3, -2e-3, 5e-4));
    f.p_T_C = T_T_C.topRightCorner<3, 1>() + Eigen::Vector3d(2e-3, -1e-3, 3e-3);
    frames.push_back(f);
  }
  const double sigma_px = 0.3;
  const EkfPredictor ekf(camera, sim.dataset.imu, t0, sim.dataset.imu_noise, frames, sigma_px);
  std::vector<double> eps(ekf.row_offset(1));
  ASSERT_TRUE(ekf.run(theta, 1, eps.data()));

  const EkfState x0 = ekf.initial_state(theta);
  const int n = ekf.row_offset(1);
  Eigen::MatrixXd H(n, 9);
  Eigen::VectorXd e(n);
  for (size_t i = 0; i < frames[0].observations.size(); ++i) {
    Eigen::Vector2d uv;
    Matrix29d Hi;
    ASSERT_TRUE(ekf_predict_corner(camera, x0, theta.R_C_B, theta.p_B_C, frames[0].observations[i].p_T, &uv, &Hi));
    H.middleRows<2>(2 * i) = Hi;
    e.segment<2>(2 * i) = frames[0].observations[i].uv - uv;
  }
  Vector9d p0;
  p0 << Eigen::Vector3d::Constant(kInitSigmaPosition * kInitSigmaPosition),
      Eigen::Vector3d::Constant(kInitSigmaVelocity * kInitSigmaVelocity),
      Eigen::Vector3d::Constant(kInitSigmaAttitude * kInitSigmaAttitude);
  const Eigen::MatrixXd S =
      H * p0.asDiagonal() * H.transpose() + sigma_px * sigma_px * Eigen::MatrixXd::Identity(n, n);
  const Eigen::LLT<Eigen::MatrixXd> llt(S);
  const Eigen::VectorXd expected = llt.matrixL().solve(e);
  for (int i = 0; i < n; ++i) EXPECT_NEAR(eps[i], expected(i), 1e-8 * (1.0 + std::abs(expected(i)))) << "row " << i;
}

}  // namespace
}  // namespace vic
