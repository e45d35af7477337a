#include "diagnose/distributions.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <unsupported/Eigen/SpecialFunctions>

namespace vic {

double chi_square_sf(double x, double dof) {
  if (!(x > 0.0)) return 1.0;
  const double a = 0.5 * dof;
  // Eigen's incomplete gamma iterates at most 2000 times: beyond a ~ 5000 use Wilson-Hilferty, whose
  // cube root of x / dof is normal with mean 1 - 2 / (9 dof) and variance 2 / (9 dof).
  if (a > 5000.0) {
    const double v = 2.0 / (9.0 * dof);
    const double z = (std::cbrt(x / dof) - (1.0 - v)) / std::sqrt(v);
    return 0.5 * std::erfc(z / std::sqrt(2.0));
  }
  return Eigen::numext::igammac(a, 0.5 * x);
}

double chi_square_log_sf(double x, double dof) {
  const double p = chi_square_sf(x, dof);
  if (p > 1e-300) return std::log(p);
  const double a = 0.5 * dof, y = 0.5 * x;
  return (a - 1.0) * std::log(y) - y - std::lgamma(a);
}

double poisson_sf(long k, double lambda) {
  if (k <= 0) return 1.0;
  // P(X >= k) = P(k, lambda), the regularised lower incomplete gamma function.
  return Eigen::numext::igamma(static_cast<double>(k), lambda);
}

std::vector<double> holm_adjusted_p_values(const std::vector<double>& p_values) {
  const size_t m = p_values.size();
  std::vector<size_t> order(m);
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return p_values[a] < p_values[b]; });
  std::vector<double> adjusted(m, 1.0);
  double running = 0.0;
  for (size_t j = 0; j < m; ++j) {
    running = std::max(running, std::min(1.0, static_cast<double>(m - j) * p_values[order[j]]));
    adjusted[order[j]] = running;
  }
  return adjusted;
}

}  // namespace vic
