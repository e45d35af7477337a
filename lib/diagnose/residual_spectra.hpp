// How a residual series' variance spreads over frequency: relative band powers of its periodogram,
// one statistic of step 2 of the diagnosis (diagnose/residual_statistics.hpp) per axis and band.
//
// The periodogram of the demeaned series x_0..x_N-1 (Eigen's FFT), P_j = |X_j|^2 / N at the Fourier
// frequencies j = 1..floor(N / 2), whose frequency as a fraction of Nyquist is j / (N / 2). Band b
// holds the frequencies in (kSpectrumBandEdges[b], kSpectrumBandEdges[b + 1]]; its relative power is
// the band's mean P_j over the mean P_j of all frequencies. For a white series E[P_j] is its
// variance at every frequency, so each relative power is ~1; a slow drift (an unmodelled bias walk,
// a scale error following the motion) raises the low band, an alternation from frame to frame the
// high one.
#pragma once

#include <array>
#include <vector>

namespace vic {

constexpr int kSpectrumBands = 3;
constexpr double kSpectrumBandEdges[kSpectrumBands + 1] = {0.0, 0.125, 0.5, 1.0};
constexpr const char* kSpectrumBandNames[kSpectrumBands] = {"low", "mid", "high"};

// The relative band powers; all 0 for a series shorter than 16 or without spread.
std::array<double, kSpectrumBands> relative_band_powers(const std::vector<double>& series);

}  // namespace vic
