// IMU integration between frames (lib/estimate/imu_integration): Phi and J against finite
// differences of the discrete map, accuracy against an analytic trajectory, Q against Monte Carlo.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "estimate/imu_integration.hpp"
#include "jacobian_check.hpp"
#include "math/so3.hpp"

namespace vic {
namespace {

// An analytic motion: R_T_B(t) = Exp(phi(t)), p_T_B(t) smooth, in a tilted gravity g_T.
struct AnalyticMotion {
  Eigen::Vector3d g_T{0.4, -0.3, -9.80};
  Eigen::Vector3d phi(double t) const { return {0.6 * std::sin(1.3 * t), 0.4 * std::cos(0.9 * t) - 0.4, 0.8 * std::sin(0.7 * t + 0.3)}; }
  Eigen::Vector3d phi_dot(double t) const { return {0.78 * std::cos(1.3 * t), -0.36 * std::sin(0.9 * t), 0.56 * std::cos(0.7 * t + 0.3)}; }
  Eigen::Vector3d p(double t) const { return {0.3 * std::sin(2.0 * t), 0.2 * std::cos(1.5 * t), 0.1 * std::sin(3.0 * t)}; }
  Eigen::Vector3d v(double t) const { return {0.6 * std::cos(2.0 * t), -0.3 * std::sin(1.5 * t), 0.3 * std::cos(3.0 * t)}; }
  Eigen::Vector3d a(double t) const { return {-1.2 * std::sin(2.0 * t), -0.45 * std::cos(1.5 * t), -0.9 * std::sin(3.0 * t)}; }
  Eigen::Matrix3d R(double t) const { return Exp(phi(t)); }
  // Body rate: R(t + dt) = R(t) Exp(Jr(phi) phi_dot dt).
  Eigen::Vector3d w_B(double t) const { return Jr(phi(t)) * phi_dot(t); }
  Eigen::Vector3d a_B(double t) const { return R(t).transpose() * (a(t) - g_T); }
};

ImuIntrinsics test_intrinsics() {
  ImuIntrinsics imu;
  imu.S_g << 1.01, 0.0, 0.0, 0.004, 0.99, 0.0, -0.003, 0.006, 1.02;
  imu.T_g << 1e-3, -2e-3, 5e-4, 3e-4, 1.5e-3, -1e-3, -7e-4, 2e-4, 8e-4;
  imu.S_a << 0.98, 0.003, -0.002, 0.005, 1.015, 0.004, -0.006, 0.002, 1.005;
  return imu;
}

// Samples of the IMU model of the conventions along the motion (no noise).
std::vector<ImuSample> make_samples(const AnalyticMotion& m, const ImuIntrinsics& imu, const Eigen::Vector3d& b_g,
                                    const Eigen::Vector3d& b_a, double rate, double duration) {
  std::vector<ImuSample> s;
  const int n = static_cast<int>(duration * rate) + 1;
  for (int i = 0; i < n; ++i) {
    const double t = i / rate;
    ImuSample x;
    x.t_ns = static_cast<int64_t>(std::llround(t * 1e9));
    const Eigen::Vector3d aB = m.a_B(t);
    x.gyro = imu.gyro(m.w_B(t), aB, b_g);
    x.accel = imu.accel(aB, b_a);
    s.push_back(x);
  }
  return s;
}

// The 40 columns of the test's perturbation: error state (15) then the IMU parameters (25).
struct IntegrationInput {
  NavState x;
  ImuIntrinsics imu;
  double ts = 0.0;
};

IntegrationInput plus(const IntegrationInput& in, const Eigen::VectorXd& d) {
  IntegrationInput o = in;
  o.x.R_T_B = Exp(Eigen::Vector3d(d.segment<3>(0))) * in.x.R_T_B;
  o.x.p_T_B += d.segment<3>(3);
  o.x.v_T_B += d.segment<3>(6);
  o.x.b_g += d.segment<3>(9);
  o.x.b_a += d.segment<3>(12);
  o.ts += d(15 + kImuParamTimeshift);
  for (int i = 0; i < 6; ++i) {
    int r, c;
    sg_entry(i, &r, &c);
    o.imu.S_g(r, c) += d(15 + kImuParamSg + i);
  }
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      o.imu.T_g(r, c) += d(15 + kImuParamTg + 3 * r + c);
      o.imu.S_a(r, c) += d(15 + kImuParamSa + 3 * r + c);
    }
  }
  return o;
}

struct NavMinus {
  Eigen::VectorXd operator()(const NavState& y, const NavState& y0) const {
    Eigen::VectorXd e(9);
    e << Log(y.R_T_B * y0.R_T_B.transpose()), y.p_T_B - y0.p_T_B, y.v_T_B - y0.v_T_B;
    return e;
  }
};

class ImuIntegrationJacobians : public ::testing::TestWithParam<double> {};

TEST_P(ImuIntegrationJacobians, PhiAndJMatchFiniteDifferences) {
  const AnalyticMotion motion;
  const ImuIntrinsics imu = test_intrinsics();
  const std::vector<ImuSample> samples =
      make_samples(motion, imu, Eigen::Vector3d(0.01, -0.02, 0.015), Eigen::Vector3d(0.05, 0.1, -0.08), 200.0, 3.0);
  const ImuIntegrator integrator(samples, 0, ImuNoise());
  // Interval ends between samples (the shift's finite difference must not cross a sample).
  const double t_a = 1.0 + GetParam(), t_b = t_a + 0.0537;
  IntegrationInput in;
  in.x.R_T_B = motion.R(t_a) * Exp(Eigen::Vector3d(0.01, 0.02, -0.01));
  in.x.p_T_B = motion.p(t_a) + Eigen::Vector3d(0.01, 0, 0);
  in.x.v_T_B = motion.v(t_a);
  in.x.b_g = Eigen::Vector3d(0.012, -0.018, 0.01);
  in.x.b_a = Eigen::Vector3d(0.04, 0.12, -0.07);
  in.imu = imu;
  in.imu.S_g(1, 0) += 0.001;
  in.ts = 0.0;

  ImuPrediction pred;
  ASSERT_TRUE(integrator.integrate(t_a, t_b, in.x, in.imu, motion.g_T, ImuIntegrator::Jacobians::kAll, &pred));
  Eigen::Matrix<double, 9, 40> J;
  J << pred.Phi_nav, pred.J_nav;
  auto f = [&](const IntegrationInput& x) {
    ImuPrediction p;
    EXPECT_TRUE(integrator.integrate(t_a + x.ts, t_b + x.ts, x.x, x.imu, motion.g_T, ImuIntegrator::Jacobians::kNone, &p));
    return p.end;
  };
  test::JacobianCheckOptions opt;
  opt.manifold_step = 1e-6;
  opt.abs_floor = 1e-3;
  test::expect_jacobian_near_manifold(f, in, plus, J, 1e-5, opt, NavMinus());
  // The bias rows of Phi are the identity, so the end biases must equal the start's.
  EXPECT_EQ(pred.end.b_g, in.x.b_g);
  EXPECT_NEAR(pred.dt, t_b - t_a, 1e-15);
}

// Offsets of t_a from a sample: mid-segment, just after a sample, just before one.
INSTANTIATE_TEST_SUITE_P(ImuIntegration, ImuIntegrationJacobians, ::testing::Values(0.0021, 0.00003, 0.00497));

TEST(ImuIntegration, NoiseFreeMatchesAnalyticTrajectory) {
  const AnalyticMotion motion;
  const ImuIntrinsics imu = test_intrinsics();
  const Eigen::Vector3d b_g(0.01, -0.02, 0.015), b_a(0.05, 0.1, -0.08);
  const std::vector<ImuSample> samples = make_samples(motion, imu, b_g, b_a, 400.0, 3.0);
  const ImuIntegrator integrator(samples, 0, ImuNoise());
  const double t_a = 1.00123, t_b = 1.05123;  // a 20 Hz frame interval, ends between samples
  NavState x;
  x.R_T_B = motion.R(t_a);
  x.p_T_B = motion.p(t_a);
  x.v_T_B = motion.v(t_a);
  x.b_g = b_g;
  x.b_a = b_a;
  ImuPrediction pred;
  ASSERT_TRUE(integrator.integrate(t_a, t_b, x, imu, motion.g_T, ImuIntegrator::Jacobians::kNone, &pred));
  // Trapezoid at 400 Hz over 50 ms with ~1 rad/s and ~1 m/s^2 of variation, plus interpolation of
  // the end samples: errors of order h^2 |w''| dt ~ 1e-7 rad, 1e-7 m, 1e-6 m/s.
  EXPECT_LT(Log(pred.end.R_T_B * motion.R(t_b).transpose()).norm(), 2e-6);
  EXPECT_LT((pred.end.p_T_B - motion.p(t_b)).norm(), 2e-7);
  EXPECT_LT((pred.end.v_T_B - motion.v(t_b)).norm(), 5e-6);
}

TEST(ImuIntegration, OutOfRangeIntervalIsRejected) {
  const AnalyticMotion motion;
  const std::vector<ImuSample> samples =
      make_samples(motion, ImuIntrinsics(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 200.0, 1.0);
  const ImuIntegrator integrator(samples, 0, ImuNoise());
  ImuPrediction pred;
  NavState x;
  EXPECT_FALSE(integrator.integrate(-0.01, 0.05, x, ImuIntrinsics(), motion.g_T, ImuIntegrator::Jacobians::kAll, &pred));
  EXPECT_FALSE(integrator.integrate(0.98, 1.02, x, ImuIntrinsics(), motion.g_T, ImuIntegrator::Jacobians::kAll, &pred));
  EXPECT_FALSE(integrator.integrate(0.5, 0.5, x, ImuIntrinsics(), motion.g_T, ImuIntegrator::Jacobians::kAll, &pred));
  EXPECT_TRUE(integrator.integrate(0.0, 1.0, x, ImuIntrinsics(), motion.g_T, ImuIntegrator::Jacobians::kAll, &pred));
}

TEST(ImuIntegration, CovarianceMatchesMonteCarlo) {
  // White noise of the imu.yaml densities on each sample (std = density * sqrt(rate)); the spread
  // of the end state over many noisy integrations against Q_nav.
  const AnalyticMotion motion;
  const ImuIntrinsics imu;  // ideal
  const double rate = 200.0;
  const std::vector<ImuSample> clean =
      make_samples(motion, imu, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), rate, 2.0);
  ImuNoise noise;
  noise.gyroscope_noise_density = 2e-3;  // large, so that nonlinear effects stay below the noise
  noise.accelerometer_noise_density = 2e-2;
  noise.update_rate = rate;
  const double t_a = 1.0012, t_b = 1.1012;  // 100 ms: two 20 Hz frame periods
  NavState x;
  x.R_T_B = motion.R(t_a);
  x.p_T_B = motion.p(t_a);
  x.v_T_B = motion.v(t_a);
  ImuPrediction nominal;
  ASSERT_TRUE(ImuIntegrator(clean, 0, noise).integrate(t_a, t_b, x, imu, motion.g_T, ImuIntegrator::Jacobians::kAll, &nominal));

  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  const int runs = 2000;
  Eigen::Matrix<double, 9, 9> C = Eigen::Matrix<double, 9, 9>::Zero();
  for (int r = 0; r < runs; ++r) {
    std::vector<ImuSample> noisy = clean;
    for (ImuSample& s : noisy) {
      for (int i = 0; i < 3; ++i) {
        s.gyro(i) += noise.gyroscope_noise_density * std::sqrt(rate) * normal(rng);
        s.accel(i) += noise.accelerometer_noise_density * std::sqrt(rate) * normal(rng);
      }
    }
    ImuPrediction p;
    ASSERT_TRUE(ImuIntegrator(noisy, 0, noise).integrate(t_a, t_b, x, imu, motion.g_T, ImuIntegrator::Jacobians::kNone, &p));
    const Eigen::VectorXd e = NavMinus()(p.end, nominal.end);
    C += e * e.transpose() / runs;
  }
  // Each variance is estimated to sqrt(2 / 2000) = 3.2 % (1 sigma); the discrete trapezoid's total
  // noise differs from the continuous model by about half a sample of 20 (2.5 %): 12 % is > 3 sigma.
  for (int i = 0; i < 9; ++i) {
    EXPECT_NEAR(C(i, i) / nominal.Q_nav(i, i), 1.0, 0.12) << "state row " << i;
  }
  // The p-v cross-covariance (correlation ~0.87) carries the structure of Q: compare correlations.
  for (int i = 0; i < 3; ++i) {
    const double rho_mc = C(3 + i, 6 + i) / std::sqrt(C(3 + i, 3 + i) * C(6 + i, 6 + i));
    const double rho_q = nominal.Q_nav(3 + i, 6 + i) / std::sqrt(nominal.Q_nav(3 + i, 3 + i) * nominal.Q_nav(6 + i, 6 + i));
    EXPECT_NEAR(rho_mc, rho_q, 0.03) << "axis " << i;
  }
  EXPECT_NEAR(nominal.var_b_g, noise.gyroscope_random_walk * noise.gyroscope_random_walk * (t_b - t_a), 1e-20);
}

}  // namespace
}  // namespace vic
