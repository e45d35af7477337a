#include "diagnose/residual_spectra.hpp"

#include <complex>
#include <unsupported/Eigen/FFT>

namespace vic {

std::array<double, kSpectrumBands> relative_band_powers(const std::vector<double>& series) {
  std::array<double, kSpectrumBands> out{};
  const int N = static_cast<int>(series.size());
  if (N < 16) return out;
  double mean = 0.0;
  for (double x : series) mean += x;
  mean /= N;
  std::vector<double> x(series.size());
  for (int i = 0; i < N; ++i) x[i] = series[i] - mean;
  std::vector<std::complex<double>> X;
  Eigen::FFT<double> fft;
  fft.fwd(X, x);
  const int J = N / 2;
  std::array<double, kSpectrumBands> sum{};
  std::array<int, kSpectrumBands> count{};
  double total = 0.0;
  for (int j = 1; j <= J; ++j) {
    const double p = std::norm(X[j]) / N;
    const double f = static_cast<double>(j) / (0.5 * N);
    int b = 0;
    while (b + 1 < kSpectrumBands && f > kSpectrumBandEdges[b + 1]) ++b;
    sum[b] += p;
    ++count[b];
    total += p;
  }
  const double mean_p = total / J;
  if (!(mean_p > 0.0)) return out;
  for (int b = 0; b < kSpectrumBands; ++b) out[b] = count[b] > 0 ? sum[b] / count[b] / mean_p : 0.0;
  return out;
}

}  // namespace vic
