// The diagnosis' statistics against independent truth: tail probabilities against closed forms,
// Holm's procedure against a worked example, the white-noise level on synthetic white noise of
// known scale, and the model names of conventions.md.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/error.hpp"
#include "diagnose/distributions.hpp"
#include "diagnose/effects.hpp"
#include "diagnose/imu_noise_level.hpp"

namespace vic {
namespace {

TEST(DiagnoseDistributions, ChiSquareTailMatchesClosedForms) {
  // dof 2: P(X > x) = exp(-x / 2); dof 1: erfc(sqrt(x / 2)).
  for (double x : {0.1, 1.0, 5.0, 30.0}) {
    EXPECT_NEAR(chi_square_sf(x, 2.0), std::exp(-0.5 * x), 1e-14);
    EXPECT_NEAR(chi_square_sf(x, 1.0), std::erfc(std::sqrt(0.5 * x)), 1e-13);
    EXPECT_NEAR(chi_square_log_sf(x, 2.0), -0.5 * x, 1e-12);
  }
  EXPECT_EQ(chi_square_sf(0.0, 3.0), 1.0);
  // The 95 % quantile of chi-square(3) is 7.814727903.
  EXPECT_NEAR(chi_square_sf(7.814727903, 3.0), 0.05, 1e-9);
  // Beyond underflow the log tail keeps ranking: dof 2 is exact, -x/2.
  EXPECT_NEAR(chi_square_log_sf(2000.0, 2.0), -1000.0, 1e-9);
  EXPECT_LT(chi_square_log_sf(3000.0, 1.0), chi_square_log_sf(2000.0, 1.0));
}

TEST(DiagnoseDistributions, PoissonTailMatchesTheSum) {
  const double lambda = 2.5;
  double below = 0.0, term = std::exp(-lambda);
  for (long k = 0; k < 8; ++k) {
    EXPECT_NEAR(poisson_sf(k, lambda), 1.0 - below, 1e-13) << k;
    below += term;
    term *= lambda / static_cast<double>(k + 1);
  }
}

TEST(DiagnoseDistributions, HolmAdjustsLikeTheWorkedExample) {
  // m = 4: sorted 0.01, 0.02, 0.03, 0.5 -> 4 * 0.01, max(0.04, 3 * 0.02), max(0.06, 2 * 0.03), 0.5.
  const std::vector<double> adjusted = holm_adjusted_p_values({0.03, 0.5, 0.01, 0.02});
  ASSERT_EQ(adjusted.size(), 4u);
  EXPECT_NEAR(adjusted[2], 0.04, 1e-15);
  EXPECT_NEAR(adjusted[3], 0.06, 1e-15);
  EXPECT_NEAR(adjusted[0], 0.06, 1e-15);
  EXPECT_NEAR(adjusted[1], 0.5, 1e-15);
  EXPECT_EQ(holm_adjusted_p_values({0.9, 0.8})[0], 1.0);
}

Dataset white_noise_imu(double scale, uint64_t seed, int n) {
  Dataset d;
  d.has_imu_noise = true;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  const double rate = 200.0;
  const double sg = d.imu_noise.gyroscope_noise_density * std::sqrt(rate) * scale;
  const double sa = d.imu_noise.accelerometer_noise_density * std::sqrt(rate) * scale;
  for (int k = 0; k < n; ++k) {
    ImuSample s;
    s.t_ns = 5000000LL * k;
    const double t = 0.005 * k;
    for (int i = 0; i < 3; ++i) {
      // A smooth motion (which the second difference removes) plus white noise.
      s.gyro(i) = 0.5 * std::sin(2.0 * M_PI * 0.5 * t + i) + sg * normal(rng);
      s.accel(i) = 2.0 * std::cos(2.0 * M_PI * 0.7 * t + i) + sa * normal(rng);
    }
    d.imu.push_back(s);
  }
  return d;
}

TEST(DiagnoseImuNoiseLevel, MeasuresTheWhiteNoiseScale) {
  for (double scale : {1.0, 3.5}) {
    const Dataset d = white_noise_imu(scale, 7, 4000);
    const ImuNoiseLevel level = measure_imu_noise_level(d, 0, d.imu.back().t_ns);
    EXPECT_EQ(level.samples, 3998);
    EXPECT_NEAR(level.pooled_ratio_sigma, std::sqrt(35.0 / (54.0 * 3998.0)), 1e-15);
    EXPECT_NEAR(level.pooled_ratio / (scale * scale), 1.0, 3.0 * level.pooled_ratio_sigma) << scale;
  }
}

TEST(DiagnoseImuNoiseLevel, ItsNullSpreadMatchesMonteCarlo) {
  // The predicted sd of r_bar against the spread over independent recordings.
  std::vector<double> r;
  for (uint64_t seed = 1; seed <= 40; ++seed) {
    const Dataset d = white_noise_imu(1.0, seed, 2000);
    r.push_back(measure_imu_noise_level(d, 0, d.imu.back().t_ns).pooled_ratio);
  }
  double mean = 0.0, var = 0.0;
  for (double x : r) mean += x / r.size();
  for (double x : r) var += (x - mean) * (x - mean) / (r.size() - 1);
  const double predicted = std::sqrt(35.0 / (54.0 * 1998.0));
  EXPECT_NEAR(mean, 1.0, 3.0 * predicted / std::sqrt(40.0));
  // 40 samples: the sd's relative error is ~1 / sqrt(2 * 39) = 11 %; allow 3 of those.
  EXPECT_NEAR(std::sqrt(var) / predicted, 1.0, 0.35);
}

TEST(DiagnoseImuNoiseLevel, RejectsDataWithoutNoiseModel) {
  Dataset d = white_noise_imu(1.0, 1, 500);
  d.has_imu_noise = false;
  EXPECT_THROW(measure_imu_noise_level(d, 0, d.imu.back().t_ns), Error);
}

TEST(DiagnoseModels, NamesFollowTheConventions) {
  DiagnosisModel m;
  ASSERT_TRUE(diagnosis_model_from_name("calibrated-no-timeshift", &m));
  EXPECT_EQ(m.name(), "calibrated-no-timeshift");
  EXPECT_FALSE(m.base_timeshift);
  m.added.push_back(Effect::kTimeshift);
  EXPECT_EQ(m.name(), "calibrated+timeshift");
  m.added.push_back(Effect::kRollingShutter);
  EXPECT_EQ(m.name(), "calibrated+timeshift+rolling_shutter");
  ASSERT_TRUE(diagnosis_model_from_name("scale-misalignment", &m));
  EXPECT_TRUE(m.base_timeshift);
  EXPECT_TRUE(m.base_contains(Effect::kGyroScale));
  EXPECT_TRUE(m.base_contains(Effect::kAccelMisalignment));
  EXPECT_FALSE(m.base_contains(Effect::kGyroGSensitivity));
  EXPECT_FALSE(diagnosis_model_from_name("calibrated-no-shift", &m));
  for (int i = 0; i < kNumEffects; ++i) {
    Effect e;
    ASSERT_TRUE(effect_from_name(effect_name(static_cast<Effect>(i)), &e));
    EXPECT_EQ(static_cast<int>(e), i);
  }
}

TEST(DiagnoseModels, OptionsEstimateTheModelsGroups) {
  DiagnosisModel m;
  m.added = {Effect::kTimeshift, Effect::kGyroScale, Effect::kImuNoiseScale, Effect::kOutliers};
  m.imu_noise_scale = 3.0;
  const CalibrationOptions o = model_options(m, 0.3, nullptr);
  EXPECT_TRUE(o.estimate_timeshift);
  EXPECT_EQ(o.extra_groups, param_group_bit(ParamGroup::kGyroScale));
  EXPECT_EQ(o.pixel_sigma_px, 0.3);
  EXPECT_EQ(o.imu_noise_scale, 3.0);
  EXPECT_EQ(o.bias_walk_scale, 3.0);
  EXPECT_EQ(o.robust_loss, CalibrationOptions::RobustLoss::kHuber);
}

}  // namespace
}  // namespace vic
