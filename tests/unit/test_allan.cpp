// Overlapping Allan variance, its equivalent degrees of freedom and chi-square intervals, against
// the definition computed directly, published edf formulas, Monte Carlo and quantile tables.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "estimate/allan.hpp"

namespace vic {
namespace {

std::vector<double> white_plus_walk(size_t n, double r, double q, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> y(n);
  double b = 0.0;
  for (size_t k = 0; k < n; ++k) {
    y[k] = 3.0 + b + std::sqrt(r) * normal(rng);
    b += std::sqrt(q) * normal(rng);
  }
  return y;
}

TEST(Allan, ClusterSizesAreALogGrid) {
  const std::vector<int64_t> m = allan_cluster_sizes(100000, 10);
  ASSERT_FALSE(m.empty());
  EXPECT_EQ(m.front(), 1);
  EXPECT_LE(m.back(), 50000);
  EXPECT_GT(m.back(), 50000 / 2);
  for (size_t i = 1; i < m.size(); ++i) {
    EXPECT_GT(m[i], m[i - 1]);
    EXPECT_LE(static_cast<double>(m[i]) / static_cast<double>(m[i - 1]), 2.0 + 1e-12);
  }
  // 10 per decade: m = 10, 100, 1000, 10000 are on it.
  for (int64_t decade : {10, 100, 1000, 10000}) {
    EXPECT_NE(std::find(m.begin(), m.end(), decade), m.end()) << decade;
  }
  EXPECT_TRUE(allan_cluster_sizes(1, 10).empty());
}

// The definition: half the mean square difference of adjacent m-sample averages, every start.
TEST(Allan, OverlappingMatchesTheDefinition) {
  const size_t n = 777;
  const std::vector<double> y = white_plus_walk(n, 1.0, 0.01, 5);
  const std::vector<int64_t> m = {1, 2, 7, 50, 200, 388};
  std::vector<double> theta, avar(m.size());
  overlapping_allan_variance(y.data(), n, m, theta, avar.data());
  for (size_t i = 0; i < m.size(); ++i) {
    const size_t mi = static_cast<size_t>(m[i]);
    double sum = 0.0;
    size_t count = 0;
    for (size_t k = 0; k + 2 * mi <= n; ++k) {
      double first = 0.0, second = 0.0;
      for (size_t j = 0; j < mi; ++j) {
        first += y[k + j];
        second += y[k + mi + j];
      }
      const double d = (second - first) / static_cast<double>(mi);
      sum += d * d;
      ++count;
    }
    EXPECT_EQ(count, n + 1 - 2 * mi);
    EXPECT_NEAR(avar[i], 0.5 * sum / static_cast<double>(count), 1e-11 * avar[i]) << "m = " << mi;
  }
}

// Howe, Allan & Barnes (1981), as tabulated in Riley NIST SP 1065: the overlapping estimator's edf
// for white FM noise is [3(N-1)/(2m) - 2(N-2)/N] 4m^2/(4m^2+5), N = n + 1 phase points. That is an
// empirical fit; the exact value should agree closely.
TEST(Allan, WhiteNoiseEdfAgreesWithHoweAllanBarnes) {
  const size_t n = 100000;
  const double N = static_cast<double>(n + 1);
  for (int64_t m : {1, 3, 10, 100, 1000}) {
    const double md = static_cast<double>(m);
    const double howe = (3.0 * (N - 1.0) / (2.0 * md) - 2.0 * (N - 2.0) / N) * 4.0 * md * md /
                        (4.0 * md * md + 5.0);
    EXPECT_NEAR(allan_edf(allan_edf_terms(n, m), 1.0, 0.0) / howe, 1.0, 0.01) << "m = " << m;
  }
}

// edf = 2 E[avar^]^2 / Var[avar^] by Monte Carlo for white noise, random walk and a mixture.
TEST(Allan, EdfMatchesMonteCarlo) {
  const size_t n = 600;
  const std::vector<int64_t> m = {3, 30, 150};
  const double cases[3][2] = {{1.0, 0.0}, {0.0, 1.0}, {1.0, 0.02}};
  std::vector<double> theta, avar(m.size());
  for (const auto& rq : cases) {
    const int trials = 4000;
    std::vector<double> s1(m.size(), 0.0), s2(m.size(), 0.0);
    for (int t = 0; t < trials; ++t) {
      const std::vector<double> y = white_plus_walk(n, rq[0], rq[1], 100 + static_cast<uint64_t>(t));
      overlapping_allan_variance(y.data(), n, m, theta, avar.data());
      for (size_t i = 0; i < m.size(); ++i) {
        s1[i] += avar[i];
        s2[i] += avar[i] * avar[i];
      }
    }
    for (size_t i = 0; i < m.size(); ++i) {
      const double mean = s1[i] / trials;
      const double var = s2[i] / trials - mean * mean;
      const double edf_mc = 2.0 * mean * mean / var;
      // The Monte Carlo variance of a chi-square-like estimate has ~sqrt(2 / trials) + kurtosis
      // relative error: ~4 % at 4000 trials for the largest m.
      EXPECT_NEAR(allan_edf(allan_edf_terms(n, m[i]), rq[0], rq[1]) / edf_mc, 1.0, 0.1)
          << "r " << rq[0] << " q " << rq[1] << " m " << m[i];
    }
  }
}

TEST(Allan, ChiSquareQuantilesMatchTables) {
  EXPECT_NEAR(chi_square_quantile(0.975, 10.0), 20.4832, 1e-4);
  EXPECT_NEAR(chi_square_quantile(0.025, 10.0), 3.24697, 1e-5);
  EXPECT_NEAR(chi_square_quantile(0.975, 1.0), 5.02389, 1e-5);
  EXPECT_NEAR(chi_square_quantile(0.025, 1.0), 0.000982069, 1e-9);
  EXPECT_NEAR(chi_square_quantile(0.95, 100.0), 124.342, 1e-3);
  EXPECT_NEAR(chi_square_quantile(0.05, 2.0), -2.0 * std::log(0.95), 1e-10);  // exponential
  // Beyond the incomplete gamma's range: chi2(k) ~ N(k, 2k) to first order.
  const double k = 2e5;
  EXPECT_NEAR(chi_square_quantile(0.975, k), k + 1.959964 * std::sqrt(2.0 * k) + 2.0 / 3.0 * (1.959964 * 1.959964 - 1.0), 0.5);
}

// With the true Allan variance of white noise (r / m) known, the 95 % intervals of independent
// records cover it in ~95 % of them.
TEST(Allan, IntervalsCoverTheTruth) {
  const size_t n = 3000;
  const std::vector<int64_t> m = {10, 100};
  std::vector<double> theta, avar(m.size());
  int covered[2] = {0, 0};
  const int trials = 400;
  for (int t = 0; t < trials; ++t) {
    const std::vector<double> y = white_plus_walk(n, 2.0, 0.0, 900 + static_cast<uint64_t>(t));
    overlapping_allan_variance(y.data(), n, m, theta, avar.data());
    for (size_t i = 0; i < m.size(); ++i) {
      double low = 0.0, high = 0.0;
      allan_variance_interval(avar[i], allan_edf(allan_edf_terms(n, m[i]), 2.0, 0.0), 0.95, &low, &high);
      const double truth = 2.0 / static_cast<double>(m[i]);
      covered[i] += low <= truth && truth <= high;
    }
  }
  // Binomial(400, 0.95): sd 4.4; +-4 sd.
  for (int c : covered) {
    EXPECT_GE(c, 362);
    EXPECT_LE(c, 397);
  }
}

// The discrete model's expected Allan variance: r / m for white noise, q (2 m^2 + 1) / (6 m) for
// the random walk (q m / 3 = K^2 tau / 3 to leading order).
TEST(Allan, ExpectedValuesOfWhiteNoiseAndRandomWalk) {
  const size_t n = 20000;
  const std::vector<int64_t> m = {1, 20, 400};
  std::vector<double> theta, avar(m.size()), mean(m.size(), 0.0);
  const int trials = 50;
  const double r = 1.0, q = 1e-3;
  for (int t = 0; t < trials; ++t) {
    const std::vector<double> y = white_plus_walk(n, r, q, 3000 + static_cast<uint64_t>(t));
    overlapping_allan_variance(y.data(), n, m, theta, avar.data());
    for (size_t i = 0; i < m.size(); ++i) mean[i] += avar[i] / trials;
  }
  for (size_t i = 0; i < m.size(); ++i) {
    const double md = static_cast<double>(m[i]);
    const double expected = r / md + q * (2.0 * md * md + 1.0) / (6.0 * md);
    const double edf = allan_edf(allan_edf_terms(n, m[i]), r, q);
    const double sd_of_mean = expected * std::sqrt(2.0 / edf / trials);
    EXPECT_NEAR(mean[i], expected, 4.0 * sd_of_mean) << "m = " << m[i];
  }
}

}  // namespace
}  // namespace vic
