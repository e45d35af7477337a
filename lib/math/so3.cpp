#include "math/so3.hpp"

#include <cmath>

namespace vic {
namespace {

// Below these angles the closed forms lose digits to cancellation; their Taylor series are used.
constexpr double kSmallAngle = 1e-4;    // sin t / t, (1 - cos t) / t^2: series error < t^4 / 120
constexpr double kSeriesAngle = 0.1;    // (t - sin t) / t^3, Jr_inv's coefficient: error < 1e-19

// sin(t) / t.
double sinc(double t) {
  if (t < kSmallAngle) return 1.0 - t * t / 6.0;
  return std::sin(t) / t;
}

// (1 - cos t) / t^2, written with the half angle so that it never cancels.
double one_minus_cos_over_t2(double t) {
  if (t < kSmallAngle) return 0.5 - t * t / 24.0;
  const double s = std::sin(0.5 * t);
  return 2.0 * s * s / (t * t);
}

// (t - sin t) / t^3 = sum_k (-1)^k t^2k / (2k + 3)!.
double t_minus_sin_over_t3(double t) {
  if (t < kSeriesAngle) {
    const double t2 = t * t;
    return 1.0 / 6.0 - t2 * (1.0 / 120.0 - t2 * (1.0 / 5040.0 - t2 * (1.0 / 362880.0 - t2 / 39916800.0)));
  }
  return (t - std::sin(t)) / (t * t * t);
}

// 1 / t^2 - (1 + cos t) / (2 t sin t) = 1 / t^2 - cot(t / 2) / (2 t): Laurent series of cot below
// kSeriesAngle; cot(t / 2) as cos / sin of the half angle stays finite through t = pi.
double jr_inv_coefficient(double t) {
  if (t < kSeriesAngle) {
    const double t2 = t * t;
    return 1.0 / 12.0 + t2 * (1.0 / 720.0 + t2 * (1.0 / 30240.0 + t2 / 1209600.0));
  }
  return 1.0 / (t * t) - std::cos(0.5 * t) / (2.0 * t * std::sin(0.5 * t));
}

}  // namespace

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d K;
  K << 0.0, -v.z(), v.y(),  //
      v.z(), 0.0, -v.x(),   //
      -v.y(), v.x(), 0.0;
  return K;
}

Eigen::Matrix3d Exp(const Eigen::Vector3d& phi) {
  const double t = phi.norm();
  const Eigen::Matrix3d K = skew(phi);
  return Eigen::Matrix3d::Identity() + sinc(t) * K + one_minus_cos_over_t2(t) * K * K;
}

Eigen::Vector3d Log(const Eigen::Matrix3d& R) { return quat_to_rotation_vector(quat_from_rotation(R)); }

Eigen::Matrix3d Jr(const Eigen::Vector3d& phi) {
  const double t = phi.norm();
  const Eigen::Matrix3d K = skew(phi);
  return Eigen::Matrix3d::Identity() - one_minus_cos_over_t2(t) * K + t_minus_sin_over_t3(t) * K * K;
}

Eigen::Matrix3d Jr_inv(const Eigen::Vector3d& phi) {
  const double t = phi.norm();
  const Eigen::Matrix3d K = skew(phi);
  return Eigen::Matrix3d::Identity() + 0.5 * K + jr_inv_coefficient(t) * K * K;
}

Eigen::Matrix3d Jl(const Eigen::Vector3d& phi) { return Jr(-phi); }

Eigen::Matrix3d Jl_inv(const Eigen::Vector3d& phi) { return Jr_inv(-phi); }

Quaternion quat_from_rotation(const Eigen::Matrix3d& R) {
  const double trace = R.trace();
  Quaternion q;
  // Shepperd 1978: divide by the largest of 4 w^2, 4 x^2, 4 y^2, 4 z^2.
  if (trace >= R(0, 0) && trace >= R(1, 1) && trace >= R(2, 2)) {
    const double s = 2.0 * std::sqrt(1.0 + trace);  // 4 w
    q << 0.25 * s, (R(2, 1) - R(1, 2)) / s, (R(0, 2) - R(2, 0)) / s, (R(1, 0) - R(0, 1)) / s;
  } else if (R(0, 0) >= R(1, 1) && R(0, 0) >= R(2, 2)) {
    const double s = 2.0 * std::sqrt(1.0 + R(0, 0) - R(1, 1) - R(2, 2));  // 4 x
    q << (R(2, 1) - R(1, 2)) / s, 0.25 * s, (R(0, 1) + R(1, 0)) / s, (R(0, 2) + R(2, 0)) / s;
  } else if (R(1, 1) >= R(2, 2)) {
    const double s = 2.0 * std::sqrt(1.0 - R(0, 0) + R(1, 1) - R(2, 2));  // 4 y
    q << (R(0, 2) - R(2, 0)) / s, (R(0, 1) + R(1, 0)) / s, 0.25 * s, (R(1, 2) + R(2, 1)) / s;
  } else {
    const double s = 2.0 * std::sqrt(1.0 - R(0, 0) - R(1, 1) + R(2, 2));  // 4 z
    q << (R(1, 0) - R(0, 1)) / s, (R(0, 2) + R(2, 0)) / s, (R(1, 2) + R(2, 1)) / s, 0.25 * s;
  }
  if (q[0] < 0.0) q = -q;
  return q.normalized();
}

Eigen::Matrix3d rotation_from_quat(const Quaternion& q_in) {
  const Quaternion q = q_in.normalized();
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  Eigen::Matrix3d R;
  R << 1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - w * z), 2.0 * (x * z + w * y),  //
      2.0 * (x * y + w * z), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - w * x),   //
      2.0 * (x * z - w * y), 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y);
  return R;
}

Quaternion quat_multiply(const Quaternion& p, const Quaternion& q) {
  const double pw = p[0], px = p[1], py = p[2], pz = p[3];
  const double qw = q[0], qx = q[1], qy = q[2], qz = q[3];
  return Quaternion(pw * qw - px * qx - py * qy - pz * qz,  //
                    pw * qx + px * qw + py * qz - pz * qy,  //
                    pw * qy - px * qz + py * qw + pz * qx,  //
                    pw * qz + px * qy - py * qx + pz * qw);
}

Quaternion quat_conjugate(const Quaternion& q) { return Quaternion(q[0], -q[1], -q[2], -q[3]); }

Eigen::Matrix4d quat_left(const Quaternion& p) {
  Eigen::Matrix4d L;
  L << p[0], -p[1], -p[2], -p[3],  //
      p[1], p[0], -p[3], p[2],     //
      p[2], p[3], p[0], -p[1],     //
      p[3], -p[2], p[1], p[0];
  return L;
}

Eigen::Matrix4d quat_right(const Quaternion& q) {
  Eigen::Matrix4d M;
  M << q[0], -q[1], -q[2], -q[3],  //
      q[1], q[0], q[3], -q[2],     //
      q[2], -q[3], q[0], q[1],     //
      q[3], q[2], -q[1], q[0];
  return M;
}

Quaternion quat_exp(const Eigen::Vector3d& v) {
  const double n = v.norm();
  Quaternion q;
  q[0] = std::cos(n);
  q.tail<3>() = sinc(n) * v;
  return q;
}

Eigen::Vector3d quat_to_rotation_vector(const Quaternion& q_in) {
  Quaternion q = q_in.normalized();
  if (q[0] < 0.0) q = -q;  // angle in [0, pi]
  const double w = q[0];
  const Eigen::Vector3d v = q.tail<3>();
  const double n = v.norm();
  // angle / n with angle = 2 atan2(n, w); its series 2 / w (1 - n^2 / (3 w^2)) near the identity.
  const double scale = n < kSmallAngle ? 2.0 / w * (1.0 - n * n / (3.0 * w * w)) : 2.0 * std::atan2(n, w) / n;
  return scale * v;
}

}  // namespace vic
