// SO(3) and unit quaternions: the rotation-vector exponential and logarithm, the right and left
// Jacobians of SO(3), and Hamilton quaternion helpers.
//
// Conventions (conventions.md): rotation vectors phi in R^3 with angle |phi| (rad) about phi / |phi|;
// perturbations act on the right, R = R^ Exp(d), so that
//   Exp(phi + d) ~= Exp(phi) Exp(Jr(phi) d)     and     Exp(phi + d) ~= Exp(Jl(phi) d) Exp(phi).
// Quaternions are Hamilton quaternions stored [w, x, y, z] (scalar first) in an Eigen::Vector4d;
// q and -q are the same rotation; rotation_from_quat(q) is the R with R v = q (0, v) q^*.
//
// Every function is stable near the angle 0 (Taylor series below a small threshold) and near pi
// (Log goes through Shepperd's quaternion extraction, never through acos of the trace).
#pragma once

#include <Eigen/Core>

namespace vic {

using Quaternion = Eigen::Vector4d;  // Hamilton, [w, x, y, z]

// [v]_x: skew(a) b = a x b.
Eigen::Matrix3d skew(const Eigen::Vector3d& v);

// Rodrigues' formula: the rotation by |phi| about phi / |phi|.
Eigen::Matrix3d Exp(const Eigen::Vector3d& phi);
// The rotation vector of R with angle in [0, pi]. R must be a rotation matrix (orthonormal, det +1);
// it is not re-orthonormalised.
Eigen::Vector3d Log(const Eigen::Matrix3d& R);

// Right Jacobian: Exp(phi + d) ~= Exp(phi) Exp(Jr(phi) d).
//   Jr = I - (1 - cos t) / t^2 [phi]_x + (t - sin t) / t^3 [phi]_x^2,  t = |phi|.
Eigen::Matrix3d Jr(const Eigen::Vector3d& phi);
// Its inverse: Log(Exp(phi) Exp(d)) ~= phi + Jr_inv(phi) d. Finite for |phi| < 2 pi.
//   Jr^-1 = I + 1/2 [phi]_x + (1 / t^2 - (1 + cos t) / (2 t sin t)) [phi]_x^2.
Eigen::Matrix3d Jr_inv(const Eigen::Vector3d& phi);
// Left Jacobian: Exp(phi + d) ~= Exp(Jl(phi) d) Exp(phi); Jl(phi) = Jr(-phi) = Jr(phi)^T.
Eigen::Matrix3d Jl(const Eigen::Vector3d& phi);
// Jl(phi)^-1 = Jr_inv(-phi).
Eigen::Matrix3d Jl_inv(const Eigen::Vector3d& phi);

// Unit quaternion of a rotation matrix (Shepperd's method: the largest of w, x, y, z is taken from
// the diagonal, the others from the off-diagonal sums). The result has w >= 0.
Quaternion quat_from_rotation(const Eigen::Matrix3d& R);
// Rotation matrix of a quaternion; q is normalised first (it must be non-zero).
Eigen::Matrix3d rotation_from_quat(const Quaternion& q);
// Hamilton product p (.) q.
Quaternion quat_multiply(const Quaternion& p, const Quaternion& q);
// q^* = [w, -x, -y, -z].
Quaternion quat_conjugate(const Quaternion& q);
// Hol 2010 eq. 34: the matrices with quat_left(p) q = p (.) q and quat_right(q) p = p (.) q.
Eigen::Matrix4d quat_left(const Quaternion& p);
Eigen::Matrix4d quat_right(const Quaternion& q);
// Hol 2010 eq. 16: e^(0, v) = (cos |v|, v / |v| sin |v|). Note the half angle: quat_exp(phi / 2) is the
// quaternion of Exp(phi), so Hol's eq. 15c, q_{t+1} = e^{-(T/2) w} (.) q_t, rotates by -T w.
Quaternion quat_exp(const Eigen::Vector3d& v);
// The rotation vector of a quaternion (q normalised first; angle in [0, pi]): Log(rotation_from_quat(q)).
Eigen::Vector3d quat_to_rotation_vector(const Quaternion& q);

}  // namespace vic
