#include "estimate/allan.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unsupported/Eigen/SpecialFunctions>

namespace vic {
namespace {

// Number of ways to write s as a sum of four integers in [0, m): inclusion-exclusion over the
// count C(s + 3, 3) of unrestricted compositions (the discrete cubic B-spline box_m^{*4}).
// The terms alternate in sign but stay below ~30 times N4's peak value (2/3) m^3, so in double
// precision the absolute error is ~1e-14 of that peak.
double four_box_count(int64_t s, int64_t m) {
  static const double binomial4[5] = {1.0, 4.0, 6.0, 4.0, 1.0};
  double total = 0.0;
  for (int k = 0; k <= 4; ++k) {
    const int64_t x = s - k * m;
    if (x < 0) break;
    const double c = static_cast<double>(x + 3) * static_cast<double>(x + 2) *
                     static_cast<double>(x + 1) / 6.0;
    total += (k % 2 == 0 ? 1.0 : -1.0) * binomial4[k] * c;
  }
  return total;
}

// The standard normal p-quantile: Newton on Phi(z) = erfc(-z / sqrt 2) / 2 = min(p, 1 - p) from
// z = 0; Phi is convex for z <= 0, so the iterates decrease monotonically to the root.
double normal_quantile(double p) {
  const double target = p < 0.5 ? p : 1.0 - p;  // solve on the lower side, z <= 0
  double z = 0.0;
  for (int i = 0; i < 100; ++i) {
    const double cdf = 0.5 * std::erfc(-z / std::sqrt(2.0));
    const double pdf = std::exp(-0.5 * z * z) / std::sqrt(2.0 * 3.14159265358979323846);
    const double step = (cdf - target) / pdf;
    z -= step;
    if (std::abs(step) < 1e-14 * std::max(1.0, std::abs(z))) break;
  }
  return p < 0.5 ? z : -z;
}

// Wilson-Hilferty: (X / k)^(1/3) is nearly normal with mean 1 - 2 / (9k), variance 2 / (9k).
double wilson_hilferty(double p, double dof) {
  const double v = 2.0 / (9.0 * dof);
  const double c = 1.0 - v + normal_quantile(p) * std::sqrt(v);
  return dof * c * c * c;
}

}  // namespace

std::vector<int64_t> allan_cluster_sizes(size_t n, int per_decade) {
  std::vector<int64_t> sizes;
  const int64_t m_max = static_cast<int64_t>(n / 2);
  if (per_decade < 1) per_decade = 1;
  for (int i = 0;; ++i) {
    const int64_t m = std::llround(std::pow(10.0, static_cast<double>(i) / per_decade));
    if (m > m_max) break;
    if (sizes.empty() || m > sizes.back()) sizes.push_back(m);
  }
  return sizes;
}

void overlapping_allan_variance(const double* y, size_t n, const std::vector<int64_t>& m,
                                std::vector<double>& theta, double* avar) {
  double mean = 0.0;
  for (size_t k = 0; k < n; ++k) mean += y[k];
  mean /= static_cast<double>(n);
  theta.resize(n + 1);
  theta[0] = 0.0;
  for (size_t k = 0; k < n; ++k) theta[k + 1] = theta[k] + (y[k] - mean);

  for (size_t i = 0; i < m.size(); ++i) {
    const size_t mi = static_cast<size_t>(m[i]);
    const size_t M = n + 1 - 2 * mi;
    const double* a = theta.data();
    const double* b = a + mi;
    const double* c = a + 2 * mi;
    // Four partial sums: independent chains for speed; the order is fixed, so results are
    // deterministic.
    double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
    size_t k = 0;
    for (; k + 4 <= M; k += 4) {
      const double d0 = c[k] - 2.0 * b[k] + a[k];
      const double d1 = c[k + 1] - 2.0 * b[k + 1] + a[k + 1];
      const double d2 = c[k + 2] - 2.0 * b[k + 2] + a[k + 2];
      const double d3 = c[k + 3] - 2.0 * b[k + 3] + a[k + 3];
      s0 += d0 * d0;
      s1 += d1 * d1;
      s2 += d2 * d2;
      s3 += d3 * d3;
    }
    for (; k < M; ++k) {
      const double d = c[k] - 2.0 * b[k] + a[k];
      s0 += d * d;
    }
    const double md = static_cast<double>(mi);
    avar[i] = ((s0 + s1) + (s2 + s3)) / (2.0 * md * md * static_cast<double>(M));
  }
}

AllanEdfTerms allan_edf_terms(size_t n, int64_t m) {
  const int64_t M = static_cast<int64_t>(n) + 1 - 2 * m;
  const int64_t J = std::min<int64_t>(M - 1, 2 * m - 1);
  auto a = [m](int64_t j) {
    return j <= m ? static_cast<double>(2 * m - 3 * j) : static_cast<double>(j - 2 * m);
  };
  auto b = [m](int64_t j) { return j <= 2 * m - 2 ? four_box_count(j + 2 * m - 2, m) : 0.0; };
  AllanEdfTerms t;
  t.M = static_cast<double>(M);
  t.a0 = a(0);
  t.b0 = b(0);
  double A = 0.0, B = 0.0, C = 0.0;
  for (int64_t j = 1; j <= J; ++j) {
    const double w = static_cast<double>(M - j);
    const double aj = a(j), bj = b(j);
    A += w * aj * aj;
    B += w * bj * bj;
    C += w * aj * bj;
  }
  t.A = t.M * t.a0 * t.a0 + 2.0 * A;
  t.B = t.M * t.b0 * t.b0 + 2.0 * B;
  t.C = t.M * t.a0 * t.b0 + 2.0 * C;
  return t;
}

double allan_edf(const AllanEdfTerms& t, double r, double q) {
  const double R0 = r * t.a0 + q * t.b0;
  return t.M * t.M * R0 * R0 / (r * r * t.A + 2.0 * r * q * t.C + q * q * t.B);
}

double chi_square_quantile(double p, double dof) {
  const double a = 0.5 * dof;
  // Eigen's incomplete gamma iterates at most 2000 times; beyond a ~ 5000 Wilson-Hilferty is
  // accurate to better than 1e-6 relative.
  if (a > 5000.0) return wilson_hilferty(p, dof);
  // Safeguarded Newton on P(a, x / 2) = p (P: the regularised lower incomplete gamma function).
  double x = std::max(wilson_hilferty(p, dof), 1e-3 * dof);
  double lo = 0.0, hi = std::numeric_limits<double>::infinity();
  const double log_norm = std::lgamma(a) + a * std::log(2.0);
  for (int i = 0; i < 200; ++i) {
    const double F = Eigen::numext::igamma(a, 0.5 * x) - p;
    if (F < 0.0) {
      lo = x;
    } else {
      hi = x;
    }
    const double pdf = std::exp((a - 1.0) * std::log(x) - 0.5 * x - log_norm);
    double next = x - F / pdf;
    if (!(next > lo && next < hi)) next = std::isfinite(hi) ? 0.5 * (lo + hi) : 2.0 * x;
    if (std::abs(next - x) <= 1e-13 * x) return next;
    x = next;
  }
  return x;
}

void allan_variance_interval(double avar, double edf, double confidence, double* low, double* high) {
  const double alpha = 1.0 - confidence;
  *low = avar * edf / chi_square_quantile(1.0 - 0.5 * alpha, edf);
  *high = avar * edf / chi_square_quantile(0.5 * alpha, edf);
}

}  // namespace vic
