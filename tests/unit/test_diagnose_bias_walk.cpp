// The pieces of the bias_instability test and of step 2's spectra (diagnose/bias_walk_test.hpp,
// diagnose/residual_spectra.hpp): the information matrix's log-determinant against a dense Cholesky
// of the same matrix, the band powers against white noise and sinusoids (analytic), and the marginal
// likelihood's walk scale on simulated data (the simulator's truth).
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <random>

#include "diagnose/bias_walk_test.hpp"
#include "diagnose/model_fit.hpp"
#include "diagnose/residual_spectra.hpp"
#include "estimate/batch_system.hpp"
#include "sim/simulator.hpp"

namespace vic {
namespace {

// A random block-tridiagonal system with a dense border, diagonally dominant (so positive definite).
BatchNormalEquations random_system(int frames, int params, std::mt19937* rng, Eigen::MatrixXd* dense) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = 15 * frames + params;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  for (int k = 0; k < frames; ++k) {
    for (int i = 0; i < 15; ++i) {
      for (int j = 0; j < 15; ++j) {
        A(15 * k + i, 15 * k + j) += u(*rng);
        if (k > 0) A(15 * (k - 1) + i, 15 * k + j) = u(*rng);
      }
      for (int p = 0; p < params; ++p) A(15 * k + i, 15 * frames + p) = u(*rng);
    }
  }
  for (int p = 0; p < params; ++p) {
    for (int q = 0; q < params; ++q) A(15 * frames + p, 15 * frames + q) = u(*rng);
  }
  A = (0.5 * (A + A.transpose())).eval();
  A.diagonal().array() += 2.0 * (30 + params);
  *dense = A;
  BatchNormalEquations eq;
  eq.resize(frames, params);
  for (int k = 0; k < frames; ++k) {
    eq.D[k] = A.block<15, 15>(15 * k, 15 * k);
    if (k > 0) eq.C[k] = A.block<15, 15>(15 * (k - 1), 15 * k);
    eq.B[k] = A.block(15 * k, 15 * frames, 15, params);
  }
  eq.A_pp = A.bottomRightCorner(params, params);
  return eq;
}

TEST(BatchLogDeterminant, MatchesTheDenseCholeskyForBothSolvers) {
  std::mt19937 rng(3);
  for (int params : {0, 7}) {
    Eigen::MatrixXd dense;
    const BatchNormalEquations eq = random_system(6, params, &rng, &dense);
    const Eigen::LLT<Eigen::MatrixXd> llt(dense);
    ASSERT_EQ(llt.info(), Eigen::Success);
    const double truth = 2.0 * llt.matrixLLT().diagonal().array().log().sum();
    for (BatchSolverMethod m : {BatchSolverMethod::kBlockElimination, BatchSolverMethod::kCholmod}) {
      BatchSolver solver(m);
      double log_det = 0.0;
      ASSERT_TRUE(solver.log_determinant(eq, &log_det));
      EXPECT_NEAR(log_det, truth, 1e-9 * std::abs(truth)) << "params " << params;
    }
  }
}

TEST(ResidualSpectra, WhiteNoiseHasUnitBandPowers) {
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 2.0);
  std::vector<double> x(8192);
  for (double& v : x) v = n(rng);
  const std::array<double, kSpectrumBands> p = relative_band_powers(x);
  // A band of m frequencies: its mean periodogram / the variance ~ Gamma(m, 1/m), sd 1/sqrt(m).
  const int J = 4096;
  for (int b = 0; b < kSpectrumBands; ++b) {
    const double m = J * (kSpectrumBandEdges[b + 1] - kSpectrumBandEdges[b]);
    EXPECT_NEAR(p[b], 1.0, 4.0 / std::sqrt(m)) << kSpectrumBandNames[b];
  }
}

TEST(ResidualSpectra, ASinusoidOnAFourierFrequencyFillsItsBandAlone) {
  const int N = 256, J = N / 2;
  // Frequencies j = 10 (fraction 10/128, low), 40 (mid), 100 (high).
  for (int j : {10, 40, 100}) {
    std::vector<double> x(N);
    for (int i = 0; i < N; ++i) x[i] = 3.0 + std::cos(2.0 * M_PI * j * i / N);
    const std::array<double, kSpectrumBands> p = relative_band_powers(x);
    const int band = j <= J / 8 ? 0 : j <= J / 2 ? 1 : 2;
    // All the power at one of the band's frequencies: the band's mean is J / m times the overall mean.
    const double m = band == 0 ? J / 8 : band == 1 ? J / 2 - J / 8 : J - J / 2;
    for (int b = 0; b < kSpectrumBands; ++b) EXPECT_NEAR(p[b], b == band ? J / m : 0.0, 1e-9) << "j " << j;
  }
}

// The marginal likelihood of the walk scale peaks near the truth: data simulated with the walk 6x
// what imu.yaml states.
TEST(BiasInstabilityTest, MarginalLikelihoodFindsTheSimulatedWalkScale) {
  SimConfig config;
  config.seed = 61;
  config.duration_s = 12.0;
  const double factor = 6.0;
  config.imu_noise.gyroscope_random_walk *= factor;
  config.imu_noise.accelerometer_random_walk *= factor;
  SimOutput sim = simulate(config);
  sim.dataset.imu_noise.gyroscope_random_walk /= factor;
  sim.dataset.imu_noise.accelerometer_random_walk /= factor;
  const DiagnosisModel base;
  const CalibrationResult fit = fit_model(sim.dataset, base, ModelFitRequest());
  const EffectTest t = bias_instability_test(sim.dataset, base, fit);
  EXPECT_EQ(t.effect, Effect::kBiasInstability);
  EXPECT_EQ(t.dof, 1);
  EXPECT_LT(t.p_value, 1e-6);
  ASSERT_EQ(t.sigma.size(), 1);
  EXPECT_LE(std::abs(t.estimate(0) - factor), 3.0 * t.sigma(0)) << t.estimate(0) << " +- " << t.sigma(0);
  // The stated walk (scale 1) is not rejected on the same trajectory without the extra walk.
  config.imu_noise = ImuNoise();
  const Dataset clean = simulate(config).dataset;
  const CalibrationResult clean_fit = fit_model(clean, base, ModelFitRequest());
  EXPECT_GT(bias_instability_test(clean, base, clean_fit).p_value, 1e-3);
}

}  // namespace
}  // namespace vic
