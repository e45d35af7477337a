// SO(3) and quaternion helpers against independent truth: matrix power series, Eigen's AngleAxis and
// Quaternion, and finite differences (jacobian_check.hpp).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <random>
#include <vector>

#include "jacobian_check.hpp"
#include "math/so3.hpp"

namespace vic {
namespace {

constexpr double kPi = 3.14159265358979323846;

// sum_k (s K)^k / (k + offset)! for K = [phi]_x: Exp (offset 0), Jl (offset 1, s = 1), Jr (offset 1,
// s = -1). Converges to machine precision for |phi| <= pi within 40 terms.
Eigen::Matrix3d skew_series(const Eigen::Vector3d& phi, double s, int offset) {
  Eigen::Matrix3d K;
  K << 0, -phi.z(), phi.y(), phi.z(), 0, -phi.x(), -phi.y(), phi.x(), 0;
  K *= s;
  Eigen::Matrix3d term = Eigen::Matrix3d::Identity();
  double factorial = 1.0;
  for (int k = 1; k <= offset; ++k) factorial *= k;
  term /= factorial;
  Eigen::Matrix3d sum = term;
  for (int k = 1; k < 40; ++k) {
    term = term * K / static_cast<double>(k + offset);
    sum += term;
  }
  return sum;
}

Eigen::Vector3d random_axis(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
}

// Rotation vectors with angles from 0 through the series thresholds to pi.
std::vector<Eigen::Vector3d> test_vectors() {
  std::mt19937 rng(7);
  std::vector<Eigen::Vector3d> v;
  const double angles[] = {0.0,  1e-12, 1e-8, 1e-5,  9.99e-5, 1.0001e-4, 1e-3,      0.05,
                           0.0999, 0.1, 0.1001, 0.5, 1.0,     2.0,       kPi - 1e-3, kPi - 1e-6};
  for (const double a : angles) {
    for (int i = 0; i < 4; ++i) v.push_back(a * random_axis(rng));
  }
  v.push_back(Eigen::Vector3d(kPi - 1e-9, 0, 0));
  v.push_back(Eigen::Vector3d(0, kPi - 1e-9, 0));
  v.push_back(Eigen::Vector3d(0, 0, kPi - 1e-9));
  return v;
}

TEST(So3, SkewIsCrossProduct) {
  const Eigen::Vector3d a(0.3, -1.2, 2.0), b(-0.7, 0.4, 1.5);
  EXPECT_TRUE((skew(a) * b).isApprox(a.cross(b), 1e-15));
}

TEST(So3, ExpMatchesAngleAxisAndSeries) {
  for (const Eigen::Vector3d& phi : test_vectors()) {
    const Eigen::Matrix3d R = Exp(phi);
    const double angle = phi.norm();
    const Eigen::Matrix3d R_eigen =
        angle > 0.0 ? Eigen::AngleAxisd(angle, phi / angle).toRotationMatrix() : Eigen::Matrix3d::Identity();
    EXPECT_LT((R - R_eigen).cwiseAbs().maxCoeff(), 2e-15) << phi.transpose();
    EXPECT_LT((R - skew_series(phi, 1.0, 0)).cwiseAbs().maxCoeff(), 2e-15) << phi.transpose();
    EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 2e-15);
    EXPECT_NEAR(R.determinant(), 1.0, 2e-15);
  }
}

TEST(So3, LogInvertsExp) {
  for (const Eigen::Vector3d& phi : test_vectors()) {
    const Eigen::Vector3d back = Log(Exp(phi));
    EXPECT_LT((back - phi).norm(), 1e-14 * std::max(1.0, phi.norm())) << phi.transpose();
  }
}

TEST(So3, ExpInvertsLogOnRandomRotations) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> angle(0.0, kPi);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(angle(rng), random_axis(rng)).toRotationMatrix();
    const Eigen::Vector3d phi = Log(R);
    EXPECT_LE(phi.norm(), kPi + 1e-15);
    EXPECT_LT((Exp(phi) - R).cwiseAbs().maxCoeff(), 3e-15);
  }
}

TEST(So3, LogAtExactlyPi) {
  // A half turn about a: R = 2 a a^T - I. Log gives +-pi a (both are correct).
  const Eigen::Vector3d a = Eigen::Vector3d(1.0, -2.0, 0.5).normalized();
  const Eigen::Matrix3d R = 2.0 * a * a.transpose() - Eigen::Matrix3d::Identity();
  const Eigen::Vector3d phi = Log(R);
  EXPECT_NEAR(phi.norm(), kPi, 1e-15);
  EXPECT_NEAR(std::fabs(phi.normalized().dot(a)), 1.0, 1e-15);
  EXPECT_LT((Exp(phi) - R).cwiseAbs().maxCoeff(), 3e-15);
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::Matrix3d R_axis = Eigen::AngleAxisd(kPi, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
    EXPECT_LT((Exp(Log(R_axis)) - R_axis).cwiseAbs().maxCoeff(), 3e-15);
  }
}

TEST(So3, JacobiansMatchSeries) {
  for (const Eigen::Vector3d& phi : test_vectors()) {
    const Eigen::Matrix3d Jr_truth = skew_series(phi, -1.0, 1);
    const Eigen::Matrix3d Jl_truth = skew_series(phi, 1.0, 1);
    EXPECT_LT((Jr(phi) - Jr_truth).cwiseAbs().maxCoeff(), 2e-15) << phi.transpose();
    EXPECT_LT((Jl(phi) - Jl_truth).cwiseAbs().maxCoeff(), 2e-15) << phi.transpose();
    EXPECT_LT((Jr_inv(phi) - Jr_truth.inverse()).cwiseAbs().maxCoeff(), 2e-14) << phi.transpose();
    EXPECT_LT((Jl_inv(phi) - Jl_truth.inverse()).cwiseAbs().maxCoeff(), 2e-14) << phi.transpose();
  }
}

TEST(So3, RightJacobianMatchesFiniteDifferencesOfExp) {
  // Jr(phi) is the Jacobian of Log(Exp(phi)^T Exp(phi + d)) at d = 0; Jl that of Log(Exp(phi + d) Exp(phi)^T).
  for (const Eigen::Vector3d& phi : test_vectors()) {
    if (phi.norm() > kPi - 1e-4) continue;  // Exp(phi + d) must not wrap past pi
    const auto f = [](const Eigen::Vector3d& x) { return Exp(x); };
    const auto plus = [](const Eigen::Vector3d& x, const Eigen::VectorXd& d) { return Eigen::Vector3d(x + d); };
    SCOPED_TRACE(::testing::Message() << "phi = " << phi.transpose());
    test::expect_jacobian_near_manifold(f, phi, plus, Jr(phi), 1e-8, {}, test::So3MinusRight());
    test::expect_jacobian_near_manifold(f, phi, plus, Jl(phi), 1e-8, {}, test::So3MinusLeft());
  }
}

TEST(So3, InverseRightJacobianMatchesFiniteDifferencesOfLog) {
  // Log(Exp(phi) Exp(d)) ~= phi + Jr_inv(phi) d.
  for (const Eigen::Vector3d& phi : test_vectors()) {
    if (phi.norm() > kPi - 1e-2) continue;  // Log is discontinuous at pi
    SCOPED_TRACE(::testing::Message() << "phi = " << phi.transpose());
    const auto log = [](const Eigen::Matrix3d& R) { return Log(R); };
    test::expect_jacobian_near_manifold(log, Exp(phi), test::So3PlusRight(), Jr_inv(phi), 1e-7);
    test::expect_jacobian_near_manifold(log, Exp(phi), test::So3PlusLeft(), Jl_inv(phi), 1e-7);
  }
}

TEST(So3, QuaternionRoundTripAndEigenAgreement) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> angle(0.0, kPi);
  std::vector<Eigen::Matrix3d> rotations;
  for (int i = 0; i < 100; ++i) rotations.push_back(Eigen::AngleAxisd(angle(rng), random_axis(rng)).toRotationMatrix());
  // Each branch of Shepperd's method: the identity, and half turns about x, y, z.
  rotations.push_back(Eigen::Matrix3d::Identity());
  for (int axis = 0; axis < 3; ++axis) {
    rotations.push_back(Eigen::AngleAxisd(kPi - 1e-7, Eigen::Vector3d::Unit(axis)).toRotationMatrix());
  }
  for (const Eigen::Matrix3d& R : rotations) {
    const Quaternion q = quat_from_rotation(R);
    EXPECT_GE(q[0], 0.0);
    EXPECT_NEAR(q.norm(), 1.0, 1e-15);
    EXPECT_LT((rotation_from_quat(q) - R).cwiseAbs().maxCoeff(), 3e-15);
    Eigen::Quaterniond qe(R);  // Hamilton; coeffs() is [x y z w]
    if (qe.w() < 0.0) qe.coeffs() = -qe.coeffs();
    EXPECT_LT((q - Quaternion(qe.w(), qe.x(), qe.y(), qe.z())).norm(), 1e-14);
  }
}

TEST(So3, QuaternionProductAndOperators) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> angle(0.0, kPi);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Matrix3d Ra = Eigen::AngleAxisd(angle(rng), random_axis(rng)).toRotationMatrix();
    const Eigen::Matrix3d Rb = Eigen::AngleAxisd(angle(rng), random_axis(rng)).toRotationMatrix();
    const Quaternion p = quat_from_rotation(Ra), q = quat_from_rotation(Rb);
    const Quaternion pq = quat_multiply(p, q);
    EXPECT_LT((rotation_from_quat(pq) - Ra * Rb).cwiseAbs().maxCoeff(), 3e-15);
    const Eigen::Quaterniond pe(p[0], p[1], p[2], p[3]), qe(q[0], q[1], q[2], q[3]);
    const Eigen::Quaterniond pqe = pe * qe;
    EXPECT_LT((pq - Quaternion(pqe.w(), pqe.x(), pqe.y(), pqe.z())).norm(), 1e-15);
    EXPECT_LT((quat_left(p) * q - pq).norm(), 1e-15);
    EXPECT_LT((quat_right(q) * p - pq).norm(), 1e-15);
    // v rotated by p: p (.) (0, v) (.) p^*.
    const Eigen::Vector3d v(0.3, -0.1, 2.0);
    const Quaternion pv = quat_multiply(quat_multiply(p, Quaternion(0.0, v.x(), v.y(), v.z())), quat_conjugate(p));
    EXPECT_NEAR(pv[0], 0.0, 1e-15);
    EXPECT_LT((pv.tail<3>() - Ra * v).norm(), 1e-14);
  }
}

TEST(So3, QuaternionExponentialIsHalfAngle) {
  // Hol 2010 eq. 16: e^(0, v) = (cos |v|, v / |v| sin |v|) is the quaternion of Exp(2 v).
  for (const Eigen::Vector3d& phi : test_vectors()) {
    const Quaternion q = quat_exp(0.5 * phi);
    EXPECT_NEAR(q.norm(), 1.0, 1e-15);
    EXPECT_LT((rotation_from_quat(q) - Exp(phi)).cwiseAbs().maxCoeff(), 3e-15) << phi.transpose();
    EXPECT_LT((quat_to_rotation_vector(q) - phi).norm(), 1e-14 * std::max(1.0, phi.norm()));
  }
  EXPECT_EQ(quat_exp(Eigen::Vector3d::Zero()), Quaternion(1.0, 0.0, 0.0, 0.0));
}

}  // namespace
}  // namespace vic
