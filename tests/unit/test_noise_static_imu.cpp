// The static-IMU simulator against the noise definitions of the conventions: discrete white noise
// std = density * sqrt(rate), random-walk increments std = random_walk * sqrt(dt), plus its ramp,
// flicker bank, stamps and determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "common/error.hpp"
#include "estimate/allan.hpp"
#include "sim/static_imu.hpp"

namespace vic {
namespace {

double sample_std(const std::vector<double>& v) {
  double mean = 0.0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  double sum = 0.0;
  for (double x : v) sum += (x - mean) * (x - mean);
  return std::sqrt(sum / static_cast<double>(v.size() - 1));
}

TEST(NoiseStaticImu, WhiteNoiseStdIsDensityTimesSqrtRate) {
  StaticImuConfig c;
  c.rate_hz = 400.0;
  c.duration_s = 100.0;
  c.gyro.noise_density << 1e-4, 2e-4, 3e-4;
  c.accel.noise_density << 1e-3, 2e-3, 3e-3;
  c.gyro.initial_bias << 0.1, -0.2, 0.3;
  const std::vector<ImuSample> imu = simulate_static_imu(c);
  ASSERT_EQ(imu.size(), 40001u);
  for (int i = 0; i < 3; ++i) {
    std::vector<double> g, a;
    for (const ImuSample& s : imu) {
      g.push_back(s.gyro[i]);
      a.push_back(s.accel[i]);
    }
    // 40001 samples: the sample std has a relative sd of 1 / sqrt(2 n) = 0.35 %.
    EXPECT_NEAR(sample_std(g) / (c.gyro.noise_density[i] * std::sqrt(400.0)), 1.0, 0.015);
    EXPECT_NEAR(sample_std(a) / (c.accel.noise_density[i] * std::sqrt(400.0)), 1.0, 0.015);
    double mean = 0.0;
    for (double x : g) mean += x;
    // The mean's sd is at most 6e-3 / sqrt(40001) = 3e-5.
    EXPECT_NEAR(mean / static_cast<double>(g.size()), c.gyro.initial_bias[i], 1.5e-4);
  }
}

TEST(NoiseStaticImu, RandomWalkIncrementStdIsRandomWalkTimesSqrtDt) {
  StaticImuConfig c;
  c.rate_hz = 100.0;
  c.duration_s = 400.0;
  c.gyro.random_walk << 1e-5, 2e-5, 4e-5;
  c.accel.random_walk << 1e-3, 2e-3, 4e-3;
  const std::vector<ImuSample> imu = simulate_static_imu(c);
  for (int i = 0; i < 3; ++i) {
    std::vector<double> dg, da;
    for (size_t k = 0; k + 1 < imu.size(); ++k) {
      dg.push_back(imu[k + 1].gyro[i] - imu[k].gyro[i]);
      da.push_back(imu[k + 1].accel[i] - imu[k].accel[i]);
    }
    EXPECT_NEAR(sample_std(dg) / (c.gyro.random_walk[i] * std::sqrt(0.01)), 1.0, 0.015);
    EXPECT_NEAR(sample_std(da) / (c.accel.random_walk[i] * std::sqrt(0.01)), 1.0, 0.015);
  }
}

TEST(NoiseStaticImu, SignalRampAndStamps) {
  StaticImuConfig c;
  c.rate_hz = 200.0;
  c.duration_s = 10.0;
  c.t0_ns = 1'000'000'000'000LL;
  c.w_B << 0.01, 0.02, 0.03;
  c.a_B << 0.1, 0.2, 9.7;
  c.gyro.rate_ramp << 1e-4, -2e-4, 0.0;
  const std::vector<ImuSample> imu = simulate_static_imu(c);
  ASSERT_EQ(imu.size(), 2001u);
  for (size_t k = 0; k < imu.size(); k += 100) {
    const double t = 0.005 * static_cast<double>(k);
    EXPECT_EQ(imu[k].t_ns, c.t0_ns + static_cast<int64_t>(k) * 5'000'000);
    EXPECT_NEAR(imu[k].gyro[0], 0.01 + 1e-4 * t, 1e-15);
    EXPECT_NEAR(imu[k].gyro[1], 0.02 - 2e-4 * t, 1e-15);
    EXPECT_EQ(imu[k].accel, c.a_B);
  }
}

TEST(NoiseStaticImu, DeterministicBySeedAndEffectsDrawFromTheirOwnStreams) {
  StaticImuConfig c;
  c.duration_s = 5.0;
  c.gyro.noise_density.setConstant(1e-4);
  c.gyro.random_walk.setConstant(1e-5);
  const std::vector<ImuSample> a = simulate_static_imu(c);
  const std::vector<ImuSample> b = simulate_static_imu(c);
  ASSERT_EQ(a.size(), b.size());
  for (size_t k = 0; k < a.size(); ++k) EXPECT_EQ(a[k].gyro, b[k].gyro);
  // Adding accel noise and a flicker term on the accel leaves the gyro samples as they were.
  StaticImuConfig d = c;
  d.accel.noise_density.setConstant(1e-3);
  d.accel.bias_instability.setConstant(1e-4);
  const std::vector<ImuSample> e = simulate_static_imu(d);
  for (size_t k = 0; k < a.size(); ++k) EXPECT_EQ(a[k].gyro, e[k].gyro);
  d = c;
  d.seed = 2;
  const std::vector<ImuSample> f = simulate_static_imu(d);
  EXPECT_NE(a[10].gyro, f[10].gyro);
}

// Flicker noise of coefficient B has the Allan variance floor (2 ln 2 / pi) B^2 (IEEE Std 952-1997
// Annex C) for tau well inside the band of the Gauss-Markov approximation. 200000 samples: the
// estimates at tau = 1 s (edf ~ 6000) and 10 s (edf ~ 600) have sd 1.8 % and 6 % per axis.
TEST(NoiseStaticImu, FlickerBankGivesTheAllanFloor) {
  StaticImuConfig c;
  c.rate_hz = 40.0;
  c.duration_s = 5000.0;
  c.flicker_tau_min_s = 0.01;
  c.flicker_tau_max_s = 10000.0;
  const double B = 1e-4;
  c.gyro.bias_instability.setConstant(B);
  const std::vector<ImuSample> imu = simulate_static_imu(c);
  const std::vector<int64_t> m = {40, 400};  // tau = 1 s and 10 s, 2-3 decades inside the band
  const double floor = 2.0 * std::log(2.0) / M_PI * B * B;
  std::vector<double> theta, y(imu.size());
  double mean_ratio[2] = {0.0, 0.0};
  for (int i = 0; i < 3; ++i) {
    for (size_t k = 0; k < imu.size(); ++k) y[k] = imu[k].gyro[i];
    double avar[2];
    overlapping_allan_variance(y.data(), y.size(), m, theta, avar);
    for (int j = 0; j < 2; ++j) mean_ratio[j] += avar[j] / floor / 3.0;
  }
  EXPECT_NEAR(mean_ratio[0], 1.0, 0.05);
  EXPECT_NEAR(mean_ratio[1], 1.0, 0.1);
}

TEST(NoiseStaticImu, RejectsImpossibleConfigs) {
  StaticImuConfig c;
  c.rate_hz = 0.0;
  EXPECT_THROW(simulate_static_imu(c), Error);
  c = StaticImuConfig();
  c.gyro.noise_density[1] = -1.0;
  EXPECT_THROW(simulate_static_imu(c), Error);
  c = StaticImuConfig();
  c.accel.bias_instability[0] = 1e-4;
  c.flicker_tau_min_s = 0.0;
  EXPECT_THROW(simulate_static_imu(c), Error);
}

}  // namespace
}  // namespace vic
