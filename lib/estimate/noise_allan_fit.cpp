#include "estimate/noise_allan_fit.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace vic {
namespace {

constexpr double kPi = 3.14159265358979323846;

// avar(tau) = basis(tau) . (N^2, K^2, B^2, R^2)
Eigen::Vector4d basis(double tau) {
  return Eigen::Vector4d(1.0 / tau, tau / 3.0, 2.0 * std::log(2.0) / kPi, 0.5 * tau * tau);
}

// min |A c - b|^2 subject to c >= 0, exactly: the optimum is the unconstrained least-squares
// solution on its own support, so it is the best of the support sets whose restricted solution is
// positive. Columns are scaled to unit norm for the QR (tau spans ~6 decades).
Eigen::Vector4d nonnegative_least_squares(const Eigen::MatrixX4d& A, const Eigen::VectorXd& b) {
  Eigen::Vector4d scale;
  for (int j = 0; j < 4; ++j) scale[j] = A.col(j).norm();
  Eigen::Vector4d best = Eigen::Vector4d::Zero();
  double best_cost = b.squaredNorm();
  for (int mask = 1; mask < 16; ++mask) {
    int cols[4], k = 0;
    bool usable = true;
    for (int j = 0; j < 4; ++j) {
      if (!(mask & (1 << j))) continue;
      if (!(scale[j] > 0.0)) usable = false;
      cols[k++] = j;
    }
    if (!usable || k > A.rows()) continue;
    Eigen::MatrixXd As(A.rows(), k);
    for (int i = 0; i < k; ++i) As.col(i) = A.col(cols[i]) / scale[cols[i]];
    const Eigen::VectorXd x = As.colPivHouseholderQr().solve(b);
    if (!((x.array() > 0.0).all())) continue;
    const double cost = (As * x - b).squaredNorm();
    if (cost < best_cost) {
      best_cost = cost;
      best.setZero();
      for (int i = 0; i < k; ++i) best[cols[i]] = x[i] / scale[cols[i]];
    }
  }
  return best;
}

}  // namespace

double AllanNoiseModel::avar(double tau) const {
  return basis(tau).dot(Eigen::Vector4d(N * N, K * K, B * B, R * R));
}

AllanNoiseModel fit_allan_noise_model(const std::vector<double>& tau, const std::vector<double>& avar,
                                      const std::vector<AllanEdfTerms>& edf_terms, double tau0) {
  const Eigen::Index count = static_cast<Eigen::Index>(tau.size());
  Eigen::MatrixX4d A(count, 4);
  Eigen::VectorXd b(count);
  std::vector<double> model(avar);  // the first weights use the measured values
  double r = 1.0, q = 0.0;          // and the edf of white noise
  Eigen::Vector4d c = Eigen::Vector4d::Zero();
  for (int iteration = 0; iteration < 50; ++iteration) {
    for (Eigen::Index i = 0; i < count; ++i) {
      const double sigma = model[i] * std::sqrt(2.0 / allan_edf(edf_terms[i], r, q));
      A.row(i) = basis(tau[i]).transpose() / sigma;
      b[i] = avar[i] / sigma;
    }
    const Eigen::Vector4d next = nonnegative_least_squares(A, b);
    const bool converged = ((next - c).array().abs() <= 1e-10 * next.array().abs()).all();
    c = next;
    if (converged) break;
    for (Eigen::Index i = 0; i < count; ++i) {
      model[i] = std::max(basis(tau[i]).dot(c), 1e-3 * avar[i]);
    }
    r = c[0] / tau0;
    q = c[1] * tau0;
    if (!(r + q > 0.0)) {
      r = 1.0;
      q = 0.0;
    }
  }
  AllanNoiseModel fit;
  fit.N = std::sqrt(c[0]);
  fit.K = std::sqrt(c[1]);
  fit.B = std::sqrt(c[2]);
  fit.R = std::sqrt(c[3]);
  return fit;
}

}  // namespace vic
