// The batch-ml error terms (lib/estimate/batch_factors): visual and inertial Jacobians against
// finite differences, and the parameter / state updates they assume.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "estimate/batch_factors.hpp"
#include "jacobian_check.hpp"
#include "math/so3.hpp"
#include "models/camera.hpp"

namespace vic {
namespace {

std::unique_ptr<CameraModel> euroc_camera() {
  return make_camera(VIC_CAMERA_PINHOLE_RADTAN,
                     {458.654, 457.296, 367.215, 248.375, -0.28340811, 0.07395907, 0.00019359, 1.76187114e-05}, 752, 480);
}

// A frame looking at the target from ~1 m in front of it (target frame: z out of the board).
NavState frame_state() {
  NavState x;
  x.R_T_B = Exp(Eigen::Vector3d(3.0, 0.2, -0.1));
  x.p_T_B = Eigen::Vector3d(0.3, 0.25, 0.9);
  x.v_T_B = Eigen::Vector3d(0.2, -0.1, 0.05);
  x.b_g = Eigen::Vector3d(0.01, -0.02, 0.03);
  x.b_a = Eigen::Vector3d(0.1, -0.05, 0.02);
  return x;
}

struct VisualInput {
  NavState x;
  Eigen::Matrix3d R_C_B;
  Eigen::Vector3d p_B_C;
};

TEST(BatchFactors, VisualJacobiansMatchFiniteDifferences) {
  const auto camera = euroc_camera();
  VisualInput in;
  in.x = frame_state();
  in.R_C_B = Exp(Eigen::Vector3d(0.05, -0.03, 1.55));
  in.p_B_C = Eigen::Vector3d(-0.02, -0.065, 0.01);
  // A target point that projects inside the image.
  const Eigen::Vector3d p_C_wanted(0.12, -0.08, 0.95);
  const Eigen::Vector3d p_T = in.x.R_T_B * (in.R_C_B.transpose() * p_C_wanted + in.p_B_C) + in.x.p_T_B;
  Eigen::Vector2d uv;
  ASSERT_TRUE(camera->project(p_C_wanted, &uv));
  uv += Eigen::Vector2d(0.7, -0.4);

  Eigen::Vector2d e;
  Eigen::Matrix<double, 2, 6> J_state, J_extrinsic;
  ASSERT_TRUE(visual_residual(*camera, in.x, in.R_C_B, in.p_B_C, p_T, uv, &e, &J_state, &J_extrinsic));
  EXPECT_NEAR(e.x(), -0.7, 1e-9);
  EXPECT_NEAR(e.y(), 0.4, 1e-9);
  Eigen::Matrix<double, 2, 12> J;
  J << J_state, J_extrinsic;
  auto plus = [](const VisualInput& a, const Eigen::VectorXd& d) {
    VisualInput o = a;
    Vector15d dx = Vector15d::Zero();
    dx.head<6>() = d.head<6>();
    apply_state_step(dx, &o.x);
    o.R_C_B = a.R_C_B * Exp(Eigen::Vector3d(d.segment<3>(6)));
    o.p_B_C += d.segment<3>(9);
    return o;
  };
  auto f = [&](const VisualInput& a) -> Eigen::Vector2d {
    Eigen::Vector2d r;
    EXPECT_TRUE(visual_residual(*camera, a.x, a.R_C_B, a.p_B_C, p_T, uv, &r, nullptr, nullptr));
    return r;
  };
  test::expect_jacobian_near_manifold(f, in, plus, J, 1e-6);

  // The factored form used for accumulation gives the same residual and Jacobian.
  Eigen::Vector2d e2;
  Eigen::Matrix<double, 2, 6> G;
  const Eigen::Matrix3d R_B_T = in.x.R_T_B.transpose();
  ASSERT_TRUE(visual_residual_factored(*camera, R_B_T, in.x.p_T_B, in.R_C_B, in.p_B_C, p_T, uv, &e2, &G));
  EXPECT_LT((e2 - e).norm(), 1e-12);
  const Eigen::Matrix<double, 2, 12> J_factored = G * visual_frame_map(R_B_T, in.p_B_C);
  EXPECT_LT((J_factored - J).cwiseAbs().maxCoeff(), 1e-9 * J.cwiseAbs().maxCoeff());
}

TEST(BatchFactors, VisualResidualOutsideDomainIsRejected) {
  const auto camera = euroc_camera();
  const NavState x = frame_state();
  const Eigen::Matrix3d R_C_B = Eigen::Matrix3d::Identity();
  // A point behind the camera.
  const Eigen::Vector3d p_T = x.R_T_B * Eigen::Vector3d(0.0, 0.0, -1.0) + x.p_T_B;
  Eigen::Vector2d e;
  EXPECT_FALSE(visual_residual(*camera, x, R_C_B, Eigen::Vector3d::Zero(), p_T, Eigen::Vector2d(300, 200), &e, nullptr, nullptr));
}

// Synthetic IMU samples: smooth rates and specific forces.
std::vector<ImuSample> synthetic_imu(double rate, double duration) {
  std::vector<ImuSample> s;
  for (int i = 0; i <= static_cast<int>(duration * rate); ++i) {
    const double t = i / rate;
    ImuSample x;
    x.t_ns = static_cast<int64_t>(std::llround(t * 1e9));
    x.gyro = Eigen::Vector3d(0.8 * std::sin(2.1 * t), -0.6 * std::cos(1.7 * t), 1.1 * std::sin(0.9 * t + 1.0));
    x.accel = Eigen::Vector3d(1.5 * std::cos(1.3 * t), 9.5 + 0.8 * std::sin(2.3 * t), -0.7 * std::sin(1.1 * t));
    s.push_back(x);
  }
  return s;
}

// Inputs of one inertial term: the two states, the tilt and the IMU parameters.
struct InertialInput {
  NavState prev, cur;
  BatchParameters params;
};

TEST(BatchFactors, InertialJacobiansMatchFiniteDifferences) {
  const ImuIntegrator integrator(synthetic_imu(200.0, 2.0), 0, ImuNoise());
  InertialInput in;
  in.params.R_T_W = Exp(Eigen::Vector3d(0.03, -0.02, 0.4));
  in.params.imu.S_g << 1.01, 0, 0, 0.003, 0.98, 0, -0.004, 0.002, 1.02;
  in.params.imu.T_g << 1e-3, 0, -2e-3, 5e-4, 1e-3, 0, 0, -1e-3, 2e-3;
  in.params.imu.S_a << 0.99, 0.002, -0.003, 0.001, 1.01, 0.004, -0.002, 0.003, 1.005;
  in.params.timeshift = 0.0031;
  in.prev = frame_state();
  const double t_a = 0.7012, t_b = 0.7512;
  // The current state near the prediction, so that the attitude residual is small but not zero.
  ImuPrediction pred;
  ASSERT_TRUE(integrator.integrate(t_a + in.params.timeshift, t_b + in.params.timeshift, in.prev, in.params.imu,
                                   in.params.g_T(), ImuIntegrator::Jacobians::kAll, &pred));
  in.cur = pred.end;
  in.cur.R_T_B = Exp(Eigen::Vector3d(0.02, -0.03, 0.01)) * in.cur.R_T_B;
  in.cur.p_T_B += Eigen::Vector3d(0.01, 0.0, -0.02);
  in.cur.b_g += Eigen::Vector3d(1e-3, 0, 0);

  Vector15d e;
  InertialJacobians J;
  inertial_residual(in.prev, in.cur, pred, in.params.d_gT_d_tilt(), &e, &J);
  // Columns: dx_prev (15), (dtheta, dp, dv)_cur (9), tilt (2), IMU parameters (25); rows: nav (9).
  Eigen::Matrix<double, 9, 15 + 9 + 2 + kImuParamDim> Ja;
  Ja << J.prev, J.cur, J.params;
  auto plus = [](const InertialInput& a, const Eigen::VectorXd& d) {
    InertialInput o = a;
    apply_state_step(Vector15d(d.head<15>()), &o.prev);
    Vector15d dc = Vector15d::Zero();
    dc.head<9>() = d.segment<9>(15);
    apply_state_step(dc, &o.cur);
    VectorFullParams dp = VectorFullParams::Zero(kFixedParamDim);
    dp.segment(param_group_offset(ParamGroup::kGravityDirection), 2 + kImuParamDim) = d.tail(2 + kImuParamDim);
    apply_parameter_step(dp, &o.params);
    return o;
  };
  auto f = [&](const InertialInput& a) -> Eigen::Matrix<double, 9, 1> {
    ImuPrediction p;
    EXPECT_TRUE(integrator.integrate(t_a + a.params.timeshift, t_b + a.params.timeshift, a.prev, a.params.imu,
                                     a.params.g_T(), ImuIntegrator::Jacobians::kNone, &p));
    Vector15d r;
    inertial_residual(a.prev, a.cur, p, a.params.d_gT_d_tilt(), &r, nullptr);
    return r.head<9>();
  };
  test::JacobianCheckOptions opt;
  opt.manifold_step = 1e-6;
  opt.abs_floor = 1e-3;
  test::expect_jacobian_near_manifold(f, in, plus, Ja, 1e-5, opt);
  // Bias rows: b_k - b_k-1.
  EXPECT_NEAR(e(9), 1e-3, 1e-15);
  EXPECT_NEAR(e(12), 0.0, 1e-15);
}

TEST(BatchFactors, GravityTiltKeepsMagnitude) {
  BatchParameters p;
  p.gravity = 9.81;
  p.R_T_W = Exp(Eigen::Vector3d(0.1, 0.2, -0.3));
  VectorFullParams d = VectorFullParams::Zero(kFixedParamDim);
  d.segment<2>(param_group_offset(ParamGroup::kGravityDirection)) << 0.05, -0.02;
  apply_parameter_step(d, &p);
  EXPECT_NEAR(p.g_T().norm(), 9.81, 1e-12);
  // The tilt Jacobian against finite differences of g_T.
  BatchParameters q = p;
  auto g_of = [&](const Eigen::Vector2d& t) -> Eigen::Vector3d {
    BatchParameters r = q;
    VectorFullParams dd = VectorFullParams::Zero(kFixedParamDim);
    dd.segment<2>(param_group_offset(ParamGroup::kGravityDirection)) = t;
    apply_parameter_step(dd, &r);
    return r.g_T();
  };
  test::expect_jacobian_near(g_of, Eigen::Vector2d::Zero().eval(), q.d_gT_d_tilt(), 1e-6);
}

}  // namespace
}  // namespace vic
