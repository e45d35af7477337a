// Absolute orientation from vector pairs: Hol 2010 Theorem 1 (Horn 1987's closed form).
//
// Given pairs (v_a_i, v_b_i) with v_a_i ~= R_a_b v_b_i and weights w_i >= 0, horn_rotation returns
// the rotation minimising   sum_i w_i || v_a_i - R_a_b v_b_i ||^2   (Hol 2010 eq. 32): the unit
// eigenvector of the largest eigenvalue of the symmetric 4x4
//   A = - sum_i w_i (0, v_a_i)_L (0, v_b_i)_R                       (Hol 2010 eq. 33, eq. 34)
// is the Hamilton quaternion q_a_b (R_a_b v = q_a_b (.) (0, v) (.) q_a_b^*).
//
// Uses: the camera-IMU rotation from gyroscope rates against camera rates, or from accelerometer
// readings against the target's vertical seen by the camera (Hol 2010 Algorithm 2).
//
// Observability: the minimiser is unique iff the largest eigenvalue of A is simple. It is not when
// there are fewer than two pairs with non-zero weight and non-zero vectors, or when all such pairs
// are parallel (a rotation about their common axis leaves the cost unchanged). horn_rotation throws
// vic::Error(VIC_ERROR_NOT_OBSERVABLE) in those cases: exactly, or numerically when the gap between
// the two largest eigenvalues is below kHornMinRelativeGap times the largest. Nearly parallel but
// noisy pairs pass that test with a small gap; HornResult::relative_gap tells the caller how well
// the rotation is determined (the rotation's covariance scales with 1 / eigenvalue gap).
#pragma once

#include <Eigen/Core>

#include "math/so3.hpp"

namespace vic {

constexpr double kHornMinRelativeGap = 1e-10;

struct HornResult {
  Eigen::Matrix3d R_a_b = Eigen::Matrix3d::Identity();
  Quaternion q_a_b = Quaternion(1.0, 0.0, 0.0, 0.0);  // w >= 0
  double lambda_max = 0.0;                             // largest eigenvalue of A
  double relative_gap = 0.0;                           // (lambda_1 - lambda_2) / lambda_1
  // The minimised cost sum_i w_i || v_a_i - R_a_b v_b_i ||^2 = sum_i w_i (|v_a_i|^2 + |v_b_i|^2) - 2 lambda_1.
  double cost = 0.0;
};

// v_a, v_b: 3 x N, column i a pair. weights: N entries >= 0, or empty for all ones.
// Throws vic::Error(VIC_ERROR_INVALID_ARGUMENT) if the sizes differ or an input is not finite or a
// weight is negative; vic::Error(VIC_ERROR_NOT_OBSERVABLE) as described above.
HornResult horn_rotation(const Eigen::Matrix3Xd& v_a, const Eigen::Matrix3Xd& v_b,
                         const Eigen::VectorXd& weights = Eigen::VectorXd());

}  // namespace vic
