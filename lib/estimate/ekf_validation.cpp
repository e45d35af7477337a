#include "estimate/ekf_validation.hpp"

#include <algorithm>
#include <cmath>
#include <unsupported/Eigen/SpecialFunctions>

#include "estimate/allan.hpp"

namespace vic {

InnovationStatistics innovation_statistics(const double* values, int n) {
  InnovationStatistics s;
  s.count = n;
  if (n < 2) return s;
  double sum = 0.0;
  for (int i = 0; i < n; ++i) sum += values[i];
  s.mean = sum / n;
  double ss = 0.0;
  for (int i = 0; i < n; ++i) ss += (values[i] - s.mean) * (values[i] - s.mean);
  s.variance = ss / (n - 1);
  // Ljung-Box over lags 1..m.
  const int m = std::min(kWhitenessLags, n - 1);
  double q = 0.0;
  for (int k = 1; k <= m; ++k) {
    double c = 0.0;
    for (int i = k; i < n; ++i) c += (values[i] - s.mean) * (values[i - k] - s.mean);
    const double rho = ss > 0.0 ? c / ss : 0.0;
    q += rho * rho / (n - k);
  }
  s.whiteness_lags = m;
  s.whiteness_q = static_cast<double>(n) * (n + 2.0) * q;
  s.whiteness_q_critical = chi_square_quantile(0.95, m);
  // The regularised upper incomplete gamma Q(m / 2, q / 2) is chi-square(m)'s survival function.
  s.whiteness_p = m > 0 ? Eigen::numext::igammac(0.5 * m, 0.5 * s.whiteness_q) : 1.0;
  // Histogram against N(0, 1).
  const double width = 2.0 * kInnovationRange / kInnovationBins;
  s.histogram_edges.resize(kInnovationBins + 1);
  for (int b = 0; b <= kInnovationBins; ++b) s.histogram_edges[b] = -kInnovationRange + b * width;
  s.histogram_counts.assign(kInnovationBins, 0);
  for (int i = 0; i < n; ++i) {
    const int b = static_cast<int>(std::floor((values[i] + kInnovationRange) / width));
    if (b >= 0 && b < kInnovationBins) ++s.histogram_counts[b];
  }
  auto Phi = [](double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); };
  s.histogram_expected.resize(kInnovationBins);
  for (int b = 0; b < kInnovationBins; ++b) {
    s.histogram_expected[b] = n * (Phi(s.histogram_edges[b + 1]) - Phi(s.histogram_edges[b]));
  }
  return s;
}

}  // namespace vic
