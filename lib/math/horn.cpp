#include "math/horn.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <string>

#include "common/error.hpp"

namespace vic {

HornResult horn_rotation(const Eigen::Matrix3Xd& v_a, const Eigen::Matrix3Xd& v_b,
                         const Eigen::VectorXd& weights) {
  const Eigen::Index n = v_a.cols();
  if (v_b.cols() != n) {
    throw Error(VIC_ERROR_INVALID_ARGUMENT, "horn_rotation: " + std::to_string(n) + " vectors v_a but " +
                                                std::to_string(v_b.cols()) + " vectors v_b");
  }
  if (weights.size() != 0 && weights.size() != n) {
    throw Error(VIC_ERROR_INVALID_ARGUMENT, "horn_rotation: " + std::to_string(weights.size()) +
                                                " weights for " + std::to_string(n) + " pairs");
  }
  if (!v_a.allFinite() || !v_b.allFinite() || !weights.allFinite()) {
    throw Error(VIC_ERROR_INVALID_ARGUMENT, "horn_rotation: non-finite input");
  }
  if (weights.size() != 0 && (weights.array() < 0.0).any()) {
    throw Error(VIC_ERROR_INVALID_ARGUMENT, "horn_rotation: negative weight");
  }

  Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
  double sum_squares = 0.0;
  int informative_pairs = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double w = weights.size() == 0 ? 1.0 : weights[i];
    const Quaternion a(0.0, v_a(0, i), v_a(1, i), v_a(2, i));
    const Quaternion b(0.0, v_b(0, i), v_b(1, i), v_b(2, i));
    A -= w * quat_left(a) * quat_right(b);  // Hol 2010 eq. 33
    sum_squares += w * (v_a.col(i).squaredNorm() + v_b.col(i).squaredNorm());
    if (w > 0.0 && v_a.col(i).squaredNorm() > 0.0 && v_b.col(i).squaredNorm() > 0.0) ++informative_pairs;
  }
  if (informative_pairs < 2) {
    throw Error(VIC_ERROR_NOT_OBSERVABLE,
                "rotation from vector pairs: " + std::to_string(informative_pairs) +
                    " usable pair(s); at least 2 non-parallel pairs are needed");
  }
  A = 0.5 * (A + A.transpose());  // symmetric in exact arithmetic (Hol 2010 Appendix B)

  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(A);  // eigenvalues ascending
  const double lambda_1 = eig.eigenvalues()[3];
  const double lambda_2 = eig.eigenvalues()[2];
  const double relative_gap = lambda_1 > 0.0 ? (lambda_1 - lambda_2) / lambda_1 : 0.0;
  if (!(relative_gap > kHornMinRelativeGap)) {
    throw Error(VIC_ERROR_NOT_OBSERVABLE,
                "rotation from vector pairs: the pairs are parallel (or opposed), so the rotation about "
                "their axis is not determined");
  }

  HornResult result;
  result.q_a_b = eig.eigenvectors().col(3).normalized();
  if (result.q_a_b[0] < 0.0) result.q_a_b = -result.q_a_b;
  result.R_a_b = rotation_from_quat(result.q_a_b);
  result.lambda_max = lambda_1;
  result.relative_gap = relative_gap;
  result.cost = std::max(0.0, sum_squares - 2.0 * lambda_1);
  return result;
}

}  // namespace vic
