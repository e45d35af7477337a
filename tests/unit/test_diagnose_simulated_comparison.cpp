// Step 2 of `vic diagnose`: the base fit's residual statistics against replicas simulated from the
// fit (diagnose/simulated_comparison.hpp). Truth: the simulator's configuration (what is hidden in
// the "measured" data) and published Student-t quantiles.
#include <gtest/gtest.h>

#include <string>

#include "diagnose/model_fit.hpp"
#include "diagnose/simulated_comparison.hpp"
#include "sim/simulator.hpp"

namespace vic {
namespace {

constexpr int kReplicas = 4;
constexpr double kFamilyAlpha = 0.01;  // Holm over the 39 statistics

SimulationComparison compare(const SimConfig& config) {
  const Dataset data = simulate(config).dataset;
  const DiagnosisModel base;  // calibrated, no time shift
  ModelFitRequest request;
  request.residual_details = true;
  const CalibrationResult fit = fit_model(data, base, request);
  return compare_with_simulation(data, base, fit, kReplicas, kFamilyAlpha, 7);
}

const StatisticComparison& find(const SimulationComparison& c, const std::string& name) {
  for (const StatisticComparison& s : c.statistics) {
    if (s.name == name) return s;
  }
  throw std::runtime_error("no statistic " + name);
}

std::string describe(const SimulationComparison& c) {
  std::string s;
  for (const StatisticComparison& x : c.statistics) {
    s += x.name + ": measured " + std::to_string(x.measured) + " simulated " + std::to_string(x.simulated_mean) +
         " +- " + std::to_string(x.simulated_sigma) + " z " + std::to_string(x.z) + " p_adj " +
         std::to_string(x.p_adjusted) + "\n";
  }
  return s;
}

TEST(StudentT, TwoSidedFivePercentQuantiles) {
  // Two-sided 5 % critical values of Student's t (standard tables).
  EXPECT_NEAR(student_t_two_sided_p(12.7062, 1), 0.05, 1e-5);
  EXPECT_NEAR(student_t_two_sided_p(4.30265, 2), 0.05, 1e-5);
  EXPECT_NEAR(student_t_two_sided_p(-3.18245, 3), 0.05, 1e-5);
  EXPECT_NEAR(student_t_two_sided_p(2.77645, 4), 0.05, 1e-5);
  EXPECT_NEAR(student_t_two_sided_p(2.57058, 5), 0.05, 1e-5);
  EXPECT_NEAR(student_t_two_sided_p(5.84091, 3), 0.01, 1e-5);
  EXPECT_DOUBLE_EQ(student_t_two_sided_p(0.0, 3), 1.0);
}

TEST(SimulatedComparison, RefitOfAReplicaAgreesWithTheFit) {
  SimConfig config;
  config.duration_s = 6.0;
  const Dataset data = simulate(config).dataset;
  ModelFitRequest request;
  request.residual_details = true;
  const CalibrationResult fit = fit_model(data, DiagnosisModel(), request);
  const Dataset replica = simulate_from_fit(data, fit, 1.0, 1.0, 3);
  ASSERT_EQ(replica.cameras[0].frames.size(), fit.details->frames.size());
  EXPECT_GE(replica.imu.front().t_ns, data.imu.front().t_ns);
  // The replica is drawn from the fitted model, so refitting it must find the fit's extrinsics
  // (the replica's truth) within 3 sigma, at a normalised cost like the fit's.
  const CalibrationResult refit = fit_model(replica, DiagnosisModel(), request);
  const Eigen::Matrix4d& A = fit.cameras[0].T_cam_imu;
  const Eigen::Matrix4d& B = refit.cameras[0].T_cam_imu;
  const Eigen::Vector3d dp = -A.topLeftCorner<3, 3>().transpose() * A.topRightCorner<3, 1>() +
                             B.topLeftCorner<3, 3>().transpose() * B.topRightCorner<3, 1>();
  for (int i = 0; i < 3; ++i) EXPECT_LE(std::abs(dp(i)), 3.0 * refit.cameras[0].sigma_translation_m(i) + 1e-9);
  EXPECT_NEAR(refit.normalized_cost, fit.normalized_cost, 0.2 * fit.normalized_cost);
}

TEST(SimulatedComparison, CleanDataDifferInNoStatistic) {
  SimConfig config;
  config.seed = 5;
  config.duration_s = 10.0;
  const SimulationComparison c = compare(config);
  ASSERT_EQ(c.statistics.size(), 15u + kSpectrumAxes * kSpectrumBands);
  EXPECT_TRUE(c.consistent) << describe(c);
  for (const StatisticComparison& s : c.statistics) EXPECT_FALSE(s.significant) << describe(c);
}

TEST(SimulatedComparison, HiddenTimeShiftShowsInTheAngularRateCorrelation) {
  SimConfig config;
  config.seed = 6;
  config.duration_s = 10.0;
  config.timeshift_cam_imu = 0.004;
  const SimulationComparison c = compare(config);
  EXPECT_FALSE(c.consistent) << describe(c);
  const StatisticComparison& w = find(c, "corr_angular_rate");
  const StatisticComparison& chi2 = find(c, "chi2_per_frame_mean");
  EXPECT_TRUE(w.significant || chi2.significant) << describe(c);
  EXPECT_GT(w.measured, w.simulated_mean) << describe(c);
}

TEST(SimulatedComparison, HiddenLineDelayShowsInTheImageRowCorrelation) {
  SimConfig config;
  config.seed = 8;
  config.duration_s = 10.0;
  config.line_delay = 30e-6;
  const SimulationComparison c = compare(config);
  const StatisticComparison& row = find(c, "corr_image_row");
  EXPECT_TRUE(row.significant) << describe(c);
  EXPECT_GT(row.measured, row.simulated_mean) << describe(c);
}

// The replicas draw the stated walk: a walk 8x stronger in the measured data shows in the fitted
// walk residuals (the states follow the drifting biases).
TEST(SimulatedComparison, HiddenBiasWalkShowsInTheWalkResiduals) {
  SimConfig config;
  config.seed = 9;
  config.duration_s = 10.0;
  config.imu_noise.gyroscope_random_walk *= 8.0;
  config.imu_noise.accelerometer_random_walk *= 8.0;
  SimOutput sim = simulate(config);
  sim.dataset.imu_noise = ImuNoise();  // imu.yaml states the default walk
  const DiagnosisModel base;
  ModelFitRequest request;
  request.residual_details = true;
  const CalibrationResult fit = fit_model(sim.dataset, base, request);
  const SimulationComparison c = compare_with_simulation(sim.dataset, base, fit, kReplicas, kFamilyAlpha, 7);
  const StatisticComparison& walk = find(c, "imu_accel_walk_chi2");
  EXPECT_TRUE(walk.significant) << describe(c);
  EXPECT_GT(walk.measured, walk.simulated_mean) << describe(c);
}

}  // namespace
}  // namespace vic
