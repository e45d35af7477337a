// Hol 2010 Theorem 1 (horn_rotation) against known rotations and against an independent SVD
// solution of the same weighted least-squares problem (Kabsch / Wahba).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <cmath>
#include <random>

#include "common/error.hpp"
#include "math/horn.hpp"
#include "math/so3.hpp"

namespace vic {
namespace {

// argmin_R sum_i w_i |a_i - R b_i|^2 by the SVD of sum_i w_i a_i b_i^T.
Eigen::Matrix3d kabsch(const Eigen::Matrix3Xd& a, const Eigen::Matrix3Xd& b, const Eigen::VectorXd& w) {
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (Eigen::Index i = 0; i < a.cols(); ++i) H += w[i] * a.col(i) * b.col(i).transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

double cost(const Eigen::Matrix3d& R, const Eigen::Matrix3Xd& a, const Eigen::Matrix3Xd& b, const Eigen::VectorXd& w) {
  double c = 0.0;
  for (Eigen::Index i = 0; i < a.cols(); ++i) c += w[i] * (a.col(i) - R * b.col(i)).squaredNorm();
  return c;
}

double angle_between(const Eigen::Matrix3d& R1, const Eigen::Matrix3d& R2) { return Log(R1.transpose() * R2).norm(); }

struct Pairs {
  Eigen::Matrix3Xd a, b;
};

Pairs make_pairs(const Eigen::Matrix3d& R_a_b, int n, double noise, std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Pairs p{Eigen::Matrix3Xd(3, n), Eigen::Matrix3Xd(3, n)};
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d b = Eigen::Vector3d(g(rng), g(rng), g(rng)) * 2.0;
    p.b.col(i) = b;
    p.a.col(i) = R_a_b * b + noise * Eigen::Vector3d(g(rng), g(rng), g(rng));
  }
  return p;
}

TEST(Horn, RecoversExactRotation) {
  std::mt19937 rng(1);
  for (const double angle : {0.0, 1e-6, 0.3, 2.0, 3.14159265358979}) {
    const Eigen::Matrix3d R = Exp(angle * Eigen::Vector3d(0.2, -0.9, 0.4).normalized());
    const Pairs p = make_pairs(R, 5, 0.0, rng);
    const HornResult h = horn_rotation(p.a, p.b);
    EXPECT_LT(angle_between(h.R_a_b, R), 1e-12) << "angle " << angle;
    EXPECT_GE(h.q_a_b[0], 0.0);
    EXPECT_NEAR(h.cost, 0.0, 1e-9);
  }
}

TEST(Horn, TwoPairsSuffice) {
  const Eigen::Matrix3d R = Exp(Eigen::Vector3d(0.4, 0.1, -1.1));
  Eigen::Matrix3Xd b(3, 2);
  b.col(0) = Eigen::Vector3d(1, 0, 0);
  b.col(1) = Eigen::Vector3d(0.5, 1, 0);
  const Eigen::Matrix3Xd a = R * b;
  EXPECT_LT(angle_between(horn_rotation(a, b).R_a_b, R), 1e-13);
}

TEST(Horn, NoisyPairsMatchSvdSolutionAndMinimiseTheCost) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> uw(0.1, 3.0);
  const Eigen::Matrix3d R = Exp(Eigen::Vector3d(-1.0, 0.5, 2.0));
  const double noise = 0.02;
  const int n = 400;
  const Pairs p = make_pairs(R, n, noise, rng);
  Eigen::VectorXd w(n);
  for (int i = 0; i < n; ++i) w[i] = uw(rng);

  const HornResult h = horn_rotation(p.a, p.b, w);
  // The same minimiser as an independent method.
  EXPECT_LT(angle_between(h.R_a_b, kabsch(p.a, p.b, w)), 1e-12);
  // The reported cost is the cost of the returned rotation.
  EXPECT_NEAR(h.cost, cost(h.R_a_b, p.a, p.b, w), 1e-9 * h.cost);
  // No nearby rotation does better.
  std::normal_distribution<double> g(0.0, 1.0);
  for (int k = 0; k < 50; ++k) {
    const Eigen::Matrix3d R_near = h.R_a_b * Exp(1e-3 * Eigen::Vector3d(g(rng), g(rng), g(rng)));
    EXPECT_GT(cost(R_near, p.a, p.b, w), h.cost);
  }
  // Close to the truth: the error's std is about noise / (|b| sqrt(n)) ~ 5e-4 rad per axis.
  EXPECT_LT(angle_between(h.R_a_b, R), 5e-3);
  EXPECT_GT(h.relative_gap, 0.1);
}

TEST(Horn, WeightsSelectThePairs) {
  // Two inconsistent sets of pairs: zero weight on the second set gives the first set's rotation.
  std::mt19937 rng(4);
  const Eigen::Matrix3d R1 = Exp(Eigen::Vector3d(0.3, 0.2, 0.1));
  const Eigen::Matrix3d R2 = Exp(Eigen::Vector3d(-1.0, 0.0, 0.7));
  const Pairs p1 = make_pairs(R1, 6, 0.0, rng), p2 = make_pairs(R2, 6, 0.0, rng);
  Eigen::Matrix3Xd a(3, 12), b(3, 12);
  a << p1.a, p2.a;
  b << p1.b, p2.b;
  Eigen::VectorXd w = Eigen::VectorXd::Zero(12);
  w.head(6).setOnes();
  EXPECT_LT(angle_between(horn_rotation(a, b, w).R_a_b, R1), 1e-12);
  w.setZero();
  w.tail(6).setOnes();
  EXPECT_LT(angle_between(horn_rotation(a, b, w).R_a_b, R2), 1e-12);
}

vic_status status_of(const Eigen::Matrix3Xd& a, const Eigen::Matrix3Xd& b, const Eigen::VectorXd& w = {}) {
  try {
    horn_rotation(a, b, w);
  } catch (const Error& e) {
    return e.status();
  }
  return VIC_OK;
}

TEST(Horn, DegenerateInputIsNotObservable) {
  const Eigen::Matrix3d R = Exp(Eigen::Vector3d(0.1, 0.2, 0.3));
  // Fewer than two pairs.
  EXPECT_EQ(status_of(Eigen::Matrix3Xd(3, 0), Eigen::Matrix3Xd(3, 0)), VIC_ERROR_NOT_OBSERVABLE);
  Eigen::Matrix3Xd b1(3, 1);
  b1.col(0) = Eigen::Vector3d(0, 0, 1);
  EXPECT_EQ(status_of(R * b1, b1), VIC_ERROR_NOT_OBSERVABLE);
  // All pairs parallel or opposed (e.g. static accelerometer readings in one pose only).
  Eigen::Matrix3Xd b(3, 4);
  const Eigen::Vector3d axis = Eigen::Vector3d(1, 2, 3).normalized();
  b << 1.0 * axis, -2.0 * axis, 0.5 * axis, 3.0 * axis;
  EXPECT_EQ(status_of(R * b, b), VIC_ERROR_NOT_OBSERVABLE);
  // Only one pair with weight or with non-zero vectors.
  Eigen::Matrix3Xd b2(3, 2);
  b2 << 1, 0, 0, 1, 0, 0;
  EXPECT_EQ(status_of(R * b2, b2, Eigen::Vector2d(1.0, 0.0)), VIC_ERROR_NOT_OBSERVABLE);
  Eigen::Matrix3Xd b3 = b2;
  b3.col(1).setZero();
  EXPECT_EQ(status_of(R * b3, b3), VIC_ERROR_NOT_OBSERVABLE);
}

TEST(Horn, MalformedInputIsInvalidArgument) {
  Eigen::Matrix3Xd a = Eigen::Matrix3Xd::Random(3, 4), b = Eigen::Matrix3Xd::Random(3, 3);
  EXPECT_EQ(status_of(a, b), VIC_ERROR_INVALID_ARGUMENT);
  b = Eigen::Matrix3Xd::Random(3, 4);
  EXPECT_EQ(status_of(a, b, Eigen::VectorXd::Ones(3)), VIC_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(status_of(a, b, -Eigen::VectorXd::Ones(4)), VIC_ERROR_INVALID_ARGUMENT);
  a(1, 2) = std::nan("");
  EXPECT_EQ(status_of(a, b), VIC_ERROR_INVALID_ARGUMENT);
}

}  // namespace
}  // namespace vic
