// The ekf-pem initialisation (lib/estimate/ekf_init): Hol 2010 Theorem 1's Jacobians (eq. 35)
// against finite differences, Algorithm 2 on static poses of a level target (estimate and
// covariance against a Monte-Carlo spread), and the static-pose detection on simulated data.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "common/error.hpp"
#include "estimate/ekf_init.hpp"
#include "jacobian_check.hpp"
#include "math/so3.hpp"
#include "sim/simulator.hpp"

namespace vic {
namespace {

struct Pairs {
  Eigen::Matrix3Xd v_a, v_b;
};

Pairs random_pairs(int n, const Eigen::Matrix3d& R_a_b, double noise, std::mt19937* rng) {
  std::normal_distribution<double> N(0.0, 1.0);
  Pairs p{Eigen::Matrix3Xd(3, n), Eigen::Matrix3Xd(3, n)};
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d b(N(*rng), N(*rng), N(*rng));
    p.v_b.col(i) = 3.0 * b;
    p.v_a.col(i) = R_a_b * p.v_b.col(i) + noise * Eigen::Vector3d(N(*rng), N(*rng), N(*rng));
  }
  return p;
}

TEST(EkfInit, Theorem1JacobiansMatchFiniteDifferences) {
  std::mt19937 rng(7);
  const Eigen::Matrix3d R = Exp(Eigen::Vector3d(0.3, -1.1, 0.7));
  const Pairs p = random_pairs(5, R, 0.05, &rng);
  std::vector<Matrix43d> D_va, D_vb;
  theorem1_with_jacobians(p.v_a, p.v_b, &D_va, &D_vb);
  for (int i = 0; i < 5; ++i) {
    test::expect_jacobian_near(
        [&](const Eigen::Vector3d& v) -> Eigen::Vector4d {
          Eigen::Matrix3Xd a = p.v_a;
          a.col(i) = v;
          return horn_rotation(a, p.v_b).q_a_b;
        },
        Eigen::Vector3d(p.v_a.col(i)), Eigen::MatrixXd(D_va[i]), 1e-5);
    test::expect_jacobian_near(
        [&](const Eigen::Vector3d& v) -> Eigen::Vector4d {
          Eigen::Matrix3Xd b = p.v_b;
          b.col(i) = v;
          return horn_rotation(p.v_a, b).q_a_b;
        },
        Eigen::Vector3d(p.v_b.col(i)), Eigen::MatrixXd(D_vb[i]), 1e-5);
  }
}

// Static poses of a level target: g_C = R_C_T g_T, u_a = -R_B_C g_C + noise.
std::vector<StaticPose> level_poses(const Eigen::Matrix3d& R_C_B, double accel_sigma, int samples, std::mt19937* rng) {
  std::normal_distribution<double> N(0.0, 1.0);
  const Eigen::Vector3d g_T(0.0, 0.0, -9.81);
  std::vector<StaticPose> poses;
  const Eigen::Vector3d tilts[4] = {{2.6, 0.2, 0.1}, {2.9, -0.4, 0.5}, {3.0, 0.5, -1.0}, {2.4, 0.0, 2.0}};
  for (const Eigen::Vector3d& tilt : tilts) {
    StaticPose p;
    p.R_T_C = Exp(tilt);  // the camera looks down at the level target from different attitudes
    p.samples = samples;
    const Eigen::Vector3d mean_noise = accel_sigma / std::sqrt(samples) * Eigen::Vector3d(N(*rng), N(*rng), N(*rng));
    p.u_a = -R_C_B.transpose() * p.R_T_C.transpose() * g_T + mean_noise;
    poses.push_back(p);
  }
  return poses;
}

TEST(EkfInit, Algorithm2RecoversTheRotationWithItsCovariance) {
  std::mt19937 rng(11);
  const Eigen::Matrix3d R_C_B = Exp(Eigen::Vector3d(0.02, -0.03, 1.57));
  const double sigma = 0.03, var = sigma * sigma;
  const int samples = 100, trials = 400;
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero(), cov_sum = Eigen::Matrix3d::Zero();
  for (int t = 0; t < trials; ++t) {
    const GravityRotation g = algorithm2_rotation(level_poses(R_C_B, sigma, samples, &rng), Eigen::Vector3d(0, 0, -9.81), var);
    const Eigen::Vector3d d = Log(R_C_B.transpose() * g.R_C_B);
    scatter += d * d.transpose() / trials;
    cov_sum += g.cov_rotation / trials;
    ASSERT_LT(g.residual_rms, 5.0 * sigma / std::sqrt(samples));
  }
  // The eq. 35 covariance against the empirical one (400 trials: +-7 % on each variance, 1 sigma).
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(scatter(i, i) / cov_sum(i, i), 1.0, 0.25) << "axis " << i;
  // Noise-free: exact.
  const GravityRotation exact = algorithm2_rotation(level_poses(R_C_B, 0.0, samples, &rng), Eigen::Vector3d(0, 0, -9.81), var);
  EXPECT_LT(Log(R_C_B.transpose() * exact.R_C_B).norm(), 1e-9);
}

TEST(EkfInit, OneVerticalDoesNotDetermineTheRotation) {
  std::mt19937 rng(3);
  std::vector<StaticPose> one = level_poses(Exp(Eigen::Vector3d(0.1, 0.2, 0.3)), 0.0, 100, &rng);
  one.resize(1);
  EXPECT_THROW(algorithm2_rotation(one, Eigen::Vector3d(0, 0, -9.81), 1e-3), Error);
}

TEST(EkfInit, FindsTheStaticStartOfASimulation) {
  SimConfig c;
  c.seed = 2;
  c.duration_s = 5.0;
  c.static_start_s = 1.5;
  const SimOutput sim = simulate(c);
  const int64_t t0 = sim.dataset.imu.front().t_ns;
  std::vector<EkfFrame> frames;
  for (const Frame& f : sim.dataset.cameras[0].frames) {
    EkfFrame e;
    e.t_cam = 1e-9 * static_cast<double>(f.t_ns - t0);
    frames.push_back(e);
  }
  const std::vector<StaticPose> poses = find_static_poses(sim.dataset.imu, t0, frames, 0.0);
  ASSERT_EQ(poses.size(), 1u);
  // The rest's accelerometer mean is gravity plus the bias: |u_a| ~ g.
  EXPECT_NEAR(poses[0].u_a.norm(), 9.81, 0.2);
  EXPECT_LT(frames[poses[0].frame].t_cam, c.static_start_s);
}

}  // namespace
}  // namespace vic
