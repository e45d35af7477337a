// Maximum likelihood of white noise + random walk on raw samples: the Kalman-filter likelihood
// against the direct Gaussian likelihood of the differenced samples, the estimates against the
// simulated truth, the intervals against their definition.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <cmath>
#include <random>
#include <vector>

#include "estimate/noise_local_level.hpp"

namespace vic {
namespace {

std::vector<double> local_level(size_t n, double r, double q, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> y(n);
  double b = 9.81;  // a large constant level (gravity on an accel axis): the diffuse start absorbs it
  for (size_t k = 0; k < n; ++k) {
    y[k] = b + std::sqrt(r) * normal(rng);
    b += std::sqrt(q) * normal(rng);
  }
  return y;
}

// d_k = y_{k+1} - y_k = w_k + v_{k+1} - v_k: tridiagonal covariance, q + 2r on the diagonal, -r
// beside it; its Gaussian log-likelihood by a sparse Cholesky factorisation.
double direct_log_likelihood(const std::vector<double>& y, double r, double q) {
  const Eigen::Index m = static_cast<Eigen::Index>(y.size()) - 1;
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::VectorXd d(m);
  for (Eigen::Index i = 0; i < m; ++i) {
    d[i] = y[static_cast<size_t>(i) + 1] - y[static_cast<size_t>(i)];
    entries.emplace_back(i, i, q + 2.0 * r);
    if (i > 0) {
      entries.emplace_back(i, i - 1, -r);
      entries.emplace_back(i - 1, i, -r);
    }
  }
  Eigen::SparseMatrix<double> S(m, m);
  S.setFromTriplets(entries.begin(), entries.end());
  const Eigen::SimplicialLLT<Eigen::SparseMatrix<double>> llt(S);
  const Eigen::SparseMatrix<double> L = llt.matrixL();
  double log_det = 0.0;
  for (Eigen::Index i = 0; i < m; ++i) log_det += 2.0 * std::log(L.coeff(i, i));
  return -0.5 * (static_cast<double>(m) * std::log(2.0 * M_PI) + log_det + d.dot(llt.solve(d)));
}

TEST(NoiseLocalLevel, KalmanLikelihoodEqualsTheDirectLikelihood) {
  const std::vector<double> y = local_level(120, 2.0, 0.05, 1);
  for (const auto& rq : {std::pair<double, double>{2.0, 0.05}, {1.0, 1e-6}, {0.3, 3.0}, {5.0, 0.0}}) {
    const double direct = direct_log_likelihood(y, rq.first, rq.second);
    EXPECT_NEAR(local_level_log_likelihood(y.data(), y.size(), rq.first, rq.second), direct,
                1e-9 * std::abs(direct))
        << "r " << rq.first << " q " << rq.second;
  }
}

// Long records reach the filter's steady state; the likelihood must not change where it switches.
TEST(NoiseLocalLevel, SteadyStateSwitchKeepsTheLikelihood) {
  const std::vector<double> y = local_level(20000, 1.0, 0.01, 2);
  const double direct = direct_log_likelihood(y, 1.0, 0.01);
  EXPECT_NEAR(local_level_log_likelihood(y.data(), y.size(), 1.0, 0.01), direct,
              1e-9 * std::abs(direct));
}

TEST(NoiseLocalLevel, RecoversTheTruthWithinItsInterval) {
  // EuRoC-like gyro at 200 Hz for 20 min: N = 1.7e-4, K = 2e-5.
  const double rate = 200.0, N = 1.7e-4, K = 2e-5;
  const double r = N * N * rate, q = K * K / rate;
  int inside_r = 0, inside_q = 0;
  const int seeds = 6;
  for (int s = 0; s < seeds; ++s) {
    const std::vector<double> y = local_level(240000, r, q, 10 + static_cast<uint64_t>(s));
    const LocalLevelFit fit = fit_local_level(y.data(), y.size(), 10.0 * q / r);
    ASSERT_TRUE(fit.converged);
    ASSERT_TRUE(fit.q_resolved);
    const double sd_r = std::sqrt(fit.covariance_log(0, 0));
    const double sd_q = std::sqrt(fit.covariance_log(1, 1));
    // Asymptotics: sd(log r) ~ sqrt(2 / n); sd(log q) ~ 4 sqrt(N / (K T)) = 0.34 here.
    EXPECT_NEAR(sd_r, std::sqrt(2.0 / 240000.0), 0.5 * std::sqrt(2.0 / 240000.0));
    EXPECT_GT(sd_q, 0.05);
    EXPECT_LT(sd_q, 0.5);
    inside_r += std::abs(std::log(fit.r / r)) < 1.96 * sd_r;
    inside_q += std::abs(std::log(fit.q / q)) < 1.96 * sd_q;
    // 4 sd: a test that fails only for a real error.
    EXPECT_LT(std::abs(std::log(fit.r / r)), 4.0 * sd_r);
    EXPECT_LT(std::abs(std::log(fit.q / q)), 4.0 * sd_q);
  }
  EXPECT_GE(inside_r, seeds - 2);
  EXPECT_GE(inside_q, seeds - 2);
}

// The reported estimate is the maximum of the exact likelihood.
TEST(NoiseLocalLevel, EstimateIsTheMaximum) {
  const std::vector<double> y = local_level(50000, 1.0, 1e-4, 3);
  const LocalLevelFit fit = fit_local_level(y.data(), y.size(), 1e-3);
  ASSERT_TRUE(fit.converged);
  const double best = local_level_log_likelihood(y.data(), y.size(), fit.r, fit.q);
  EXPECT_NEAR(best, fit.log_likelihood, 1e-6 * std::abs(best));
  for (double fr : {0.99, 1.01}) {
    for (double fq : {0.8, 1.0, 1.25}) {
      EXPECT_LT(local_level_log_likelihood(y.data(), y.size(), fit.r * fr, fit.q * fq), best);
    }
  }
  EXPECT_LT(local_level_log_likelihood(y.data(), y.size(), fit.r, fit.q * 0.8), best);
  EXPECT_LT(local_level_log_likelihood(y.data(), y.size(), fit.r, fit.q * 1.25), best);
}

// Pure white noise: when the likelihood peaks at q -> 0, the upper bound is where the profile
// likelihood (maximised over r) has dropped by 1.92.
TEST(NoiseLocalLevel, UnresolvedRandomWalkHasAProfileUpperBound) {
  int unresolved = 0;
  for (uint64_t seed = 20; seed < 30; ++seed) {
    const std::vector<double> y = local_level(20000, 1.0, 0.0, seed);
    const LocalLevelFit fit = fit_local_level(y.data(), y.size(), 1e-6);
    ASSERT_TRUE(fit.converged);
    EXPECT_NEAR(fit.r, 1.0, 5.0 * std::sqrt(2.0 / 20000.0));
    if (fit.q_resolved) continue;
    ++unresolved;
    EXPECT_EQ(fit.q, 0.0);
    EXPECT_NEAR(fit.covariance_log(0, 0), 2.0 / 19999.0, 1e-15);
    ASSERT_GT(fit.q_upper95, 0.0);
    // Profile over r at lambda = q_upper95 / r: golden-section search on log r.
    const double lambda = fit.q_upper95 / fit.r;
    auto at = [&](double log_r) {
      const double rr = std::exp(log_r);
      return local_level_log_likelihood(y.data(), y.size(), rr, lambda * rr);
    };
    double a = std::log(fit.r) - 0.2, b = std::log(fit.r) + 0.2;
    const double g = 0.5 * (std::sqrt(5.0) - 1.0);
    for (int i = 0; i < 40; ++i) {
      const double c = b - g * (b - a), d = a + g * (b - a);
      if (at(c) > at(d)) {
        b = d;
      } else {
        a = c;
      }
    }
    const double profile = at(0.5 * (a + b));
    const double sup = local_level_log_likelihood(y.data(), y.size(), fit.r, 0.0);
    EXPECT_NEAR(sup - profile, 1.9207, 0.02);
  }
  // Under q = 0 the maximum sits on the boundary about half the time.
  EXPECT_GE(unresolved, 2);
}

}  // namespace
}  // namespace vic
