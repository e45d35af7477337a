// vic noise end to end in the engine: simulated static recordings with known noise (the truth),
// a moved unit, the real EuRoC calibration sequence (it moves), and malformed recordings.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "estimate/noise_identification.hpp"
#include "io/euroc.hpp"
#include "sim/static_imu.hpp"
#include "euroc_reference.hpp"
#include "static_imu_setups.hpp"

namespace vic {
namespace {

// Runs f and returns the vic::Error it throws (status VIC_OK if it throws none).
template <class F>
Error error_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e;
  }
  return Error(VIC_OK, "");
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

bool any_warning_contains(const NoiseIdentification& r, const std::string& part) {
  return std::any_of(r.warnings.begin(), r.warnings.end(),
                     [&](const std::string& w) { return contains(w, part); });
}

// Acceptance 1, the quick version (the bench runs >= 20 seeds): 30 min at 200 Hz, white noise
// within +-10 %, random walk within +-30 %, and the truth inside the 95 % intervals.
TEST(NoiseIdentification, RecoversSimulatedWhiteNoiseAndRandomWalk) {
  int intervals = 0, covered = 0;
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    const StaticImuConfig c = test::euroc_like_static_imu(1800.0, seed);
    const NoiseIdentification r = identify_imu_noise(simulate_static_imu(c), "sim");
    EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
    const NoiseTriadEstimate* triads[2] = {&r.gyro, &r.accel};
    const StaticTriadNoise* truth[2] = {&c.gyro, &c.accel};
    for (int t = 0; t < 2; ++t) {
      for (int i = 0; i < 3; ++i) {
        const NoiseAxisEstimate& a = triads[t]->axes[i];
        const double N = truth[t]->noise_density[i], K = truth[t]->random_walk[i];
        ASSERT_TRUE(a.random_walk_resolved);
        EXPECT_NEAR(a.noise_density / N, 1.0, 0.10) << "seed " << seed << " triad " << t << " axis " << i;
        EXPECT_NEAR(a.random_walk / K, 1.0, 0.30) << "seed " << seed << " triad " << t << " axis " << i;
        // Within 4 of its own standard deviations (the interval is +-1.96).
        const double sd_log_K = std::log(a.random_walk_ci95[1] / a.random_walk) / 1.96;
        EXPECT_LT(std::abs(std::log(a.random_walk / K)), 4.0 * sd_log_K);
        intervals += 2;
        covered += a.noise_density_ci95[0] <= N && N <= a.noise_density_ci95[1];
        covered += a.random_walk_ci95[0] <= K && K <= a.random_walk_ci95[1];
      }
    }
  }
  // 36 intervals at 95 %: 1.8 misses expected; 7 or more has probability ~0.2 %.
  EXPECT_GE(covered, intervals - 6);
}

TEST(NoiseIdentification, KalibrKeysTakeTheWorstAxis) {
  const NoiseIdentification r =
      identify_imu_noise(simulate_static_imu(test::euroc_like_static_imu(600.0, 7)), "sim");
  auto max_of = [](const NoiseTriadEstimate& t, double NoiseAxisEstimate::*field) {
    return std::max({t.axes[0].*field, t.axes[1].*field, t.axes[2].*field});
  };
  EXPECT_EQ(r.kalibr.gyroscope_noise_density, max_of(r.gyro, &NoiseAxisEstimate::noise_density));
  EXPECT_EQ(r.kalibr.accelerometer_noise_density, max_of(r.accel, &NoiseAxisEstimate::noise_density));
  EXPECT_EQ(r.kalibr.gyroscope_random_walk, max_of(r.gyro, &NoiseAxisEstimate::random_walk));
  EXPECT_EQ(r.kalibr.accelerometer_random_walk, max_of(r.accel, &NoiseAxisEstimate::random_walk));
  EXPECT_EQ(r.gyro.worst_noise_density_axis, 2);  // the truth's largest: 1.8e-4 on z
  EXPECT_EQ(r.accel.worst_noise_density_axis, 1);  // 2.1e-3 on y
  EXPECT_NEAR(r.kalibr.update_rate, 200.0, 1e-9);
  EXPECT_EQ(r.samples, 120001u);
  EXPECT_NEAR(r.duration_s, 600.0, 1e-9);
  // The curves: one value per tau, the interval around the estimate.
  for (const NoiseAxisEstimate& a : r.gyro.axes) {
    ASSERT_EQ(a.adev.size(), r.tau_s.size());
    for (size_t i = 0; i < a.adev.size(); ++i) {
      EXPECT_LT(a.adev_ci95_low[i], a.adev[i]);
      EXPECT_GT(a.adev_ci95_high[i], a.adev[i]);
      EXPECT_NEAR(a.model_adev[i],
                  std::sqrt(a.noise_density * a.noise_density / r.tau_s[i] +
                            a.random_walk * a.random_walk * r.tau_s[i] / 3.0),
                  1e-12 * a.model_adev[i]);
    }
  }
}

TEST(NoiseIdentification, SameInputSameOutput) {
  const std::vector<ImuSample> imu = simulate_static_imu(test::euroc_like_static_imu(300.0, 3));
  const NoiseIdentification a = identify_imu_noise(imu, "sim");
  const NoiseIdentification b = identify_imu_noise(imu, "sim");
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(a.gyro.axes[i].noise_density, b.gyro.axes[i].noise_density);
    EXPECT_EQ(a.accel.axes[i].random_walk, b.accel.axes[i].random_walk);
    EXPECT_EQ(a.gyro.axes[i].adev, b.gyro.axes[i].adev);
  }
}

// Bias instability (flicker) and a rate ramp: reported by the Allan fit, with warnings that the
// white + random-walk model leaves them out.
TEST(NoiseIdentification, ReportsBiasInstabilityAndRateRamp) {
  StaticImuConfig c = test::euroc_like_static_imu(1800.0, 11);
  const double B = 3e-4, R = 1e-3;
  c.gyro.bias_instability.setConstant(B);
  c.accel.rate_ramp.setConstant(R);
  const NoiseIdentification r = identify_imu_noise(simulate_static_imu(c), "sim");
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(r.gyro.axes[i].allan.B / B, 1.0, 0.1) << "axis " << i;
    EXPECT_NEAR(r.accel.axes[i].allan.R / R, 1.0, 0.3) << "axis " << i;
  }
  EXPECT_TRUE(any_warning_contains(r, "gyro x: its bias instability"));
  EXPECT_TRUE(any_warning_contains(r, "accel z: a rate ramp"));
}

TEST(NoiseIdentification, ShortRecordingWarnsThatTheRandomWalkNeedsLonger) {
  const NoiseIdentification r =
      identify_imu_noise(simulate_static_imu(test::euroc_like_static_imu(60.0, 5)), "sim");
  ASSERT_TRUE(any_warning_contains(r, "gyroscope_random_walk: this 60 s recording"));
  EXPECT_TRUE(any_warning_contains(r, "at rest would identify it to +-20 %"));
  // No such warning for the accelerometer's random walk: it dominates after ~1 s.
  EXPECT_FALSE(any_warning_contains(r, "accelerometer_random_walk"));
}

// No random walk at all: axes whose likelihood peaks at q -> 0 report 0 with the interval
// [0, upper bound], their white noise keeps its interval, and a Kalibr key from such an axis holds
// the upper bound, with a warning.
TEST(NoiseIdentification, WhiteNoiseOnlyGivesRandomWalkUpperBounds) {
  StaticImuConfig c = test::euroc_like_static_imu(60.0, 8);
  c.gyro.random_walk.setZero();
  c.accel.random_walk.setZero();
  const NoiseIdentification r = identify_imu_noise(simulate_static_imu(c), "sim");
  int unresolved = 0;
  const NoiseTriadEstimate* triads[2] = {&r.gyro, &r.accel};
  const StaticTriadNoise* truth[2] = {&c.gyro, &c.accel};
  for (int t = 0; t < 2; ++t) {
    for (int i = 0; i < 3; ++i) {
      const NoiseAxisEstimate& a = triads[t]->axes[i];
      const double N = truth[t]->noise_density[i];
      EXPECT_LT(a.noise_density_ci95[0], N * (1.0 - 1e-3));  // a real interval, around the truth
      EXPECT_GT(a.noise_density_ci95[1], N * (1.0 + 1e-3));
      EXPECT_NEAR(a.noise_density / N, 1.0, 0.03);
      if (a.random_walk_resolved) continue;
      ++unresolved;
      EXPECT_EQ(a.random_walk, 0.0);
      EXPECT_EQ(a.random_walk_ci95[0], 0.0);
      EXPECT_GT(a.random_walk_ci95[1], 0.0);
    }
  }
  ASSERT_GE(unresolved, 1);
  const NoiseAxisEstimate& g = r.gyro.axes[r.gyro.worst_random_walk_axis];
  if (!g.random_walk_resolved) {
    EXPECT_TRUE(r.gyroscope_random_walk_is_bound);
    EXPECT_EQ(r.kalibr.gyroscope_random_walk, g.random_walk_ci95[1]);
    EXPECT_TRUE(any_warning_contains(r, "cannot tell the bias random walk"));
  }
}

TEST(NoiseIdentification, MovedUnitIsNotStatic) {
  std::vector<ImuSample> imu = simulate_static_imu(test::euroc_like_static_imu(120.0, 2));
  // At t = 60 s the unit turns by 1 rad about x in 2 s and stays there.
  const double g = std::hypot(0.2, 9.8);
  for (size_t k = 0; k < imu.size(); ++k) {
    const double t = 0.005 * static_cast<double>(k);
    if (t < 60.0) continue;
    const double angle = std::min(t - 60.0, 2.0) * 0.5;
    if (t < 62.0) imu[k].gyro.x() += 0.5;
    imu[k].accel.y() += g * std::sin(angle);
    imu[k].accel.z() += g * (std::cos(angle) - 1.0);
  }
  const Error e = error_of([&] { identify_imu_noise(imu, "moved.csv"); });
  EXPECT_EQ(e.status(), VIC_ERROR_NOT_OBSERVABLE);
  EXPECT_TRUE(contains(e.what(), "moved.csv: the recording is not static: the unit moved at t = 6"))
      << e.what();
}

TEST(NoiseIdentification, KnockIsAWarningNotMotion) {
  std::vector<ImuSample> imu = simulate_static_imu(test::euroc_like_static_imu(120.0, 4));
  for (size_t k = 12000; k < 12010; ++k) imu[k].accel.z() += 2.0;  // 2 m/s^2 for 50 ms
  const NoiseIdentification r = identify_imu_noise(imu, "sim");
  EXPECT_TRUE(any_warning_contains(r, "a disturbance at t = 60")) << r.warnings.size();
}

TEST(NoiseIdentification, EurocCalibrationSequenceMoves) {
  const std::string csv = test::euroc_dir() + "/mav0/imu0/data.csv";
  const Error e = error_of([&] { identify_imu_noise(load_imu_csv(csv), csv); });
  EXPECT_EQ(e.status(), VIC_ERROR_NOT_OBSERVABLE) << e.what();
  EXPECT_TRUE(contains(e.what(), "the recording is not static")) << e.what();
}

TEST(NoiseIdentification, BadInputGetsClearMessages) {
  const std::vector<ImuSample> good = simulate_static_imu(test::euroc_like_static_imu(30.0, 9));
  auto expect_bad = [](const std::vector<ImuSample>& imu, const std::string& part) {
    const Error e = error_of([&] { identify_imu_noise(imu, "imu.csv"); });
    EXPECT_EQ(e.status(), VIC_ERROR_BAD_INPUT) << part;
    EXPECT_TRUE(contains(e.what(), "imu.csv: ")) << e.what();
    EXPECT_TRUE(contains(e.what(), part)) << e.what();
  };
  expect_bad(simulate_static_imu(test::euroc_like_static_imu(5.0, 9)), "the recording is too short: 5.000 s");
  expect_bad({}, "too short");

  std::vector<ImuSample> imu = good;
  imu[100].gyro.y() = std::nan("");
  expect_bad(imu, "IMU sample 100 (t = 500000000 ns): gyro y is not finite");

  imu = good;
  std::swap(imu[200].t_ns, imu[201].t_ns);
  expect_bad(imu, "timestamps must strictly increase");

  imu = good;
  for (ImuSample& s : imu) s.accel /= 9.81;  // in g, not m/s^2
  expect_bad(imu, "accelerations in m/s^2");

  imu = good;
  for (ImuSample& s : imu) s.gyro.z() = 0.0;
  expect_bad(imu, "gyro z is constant");

  imu = good;  // 5 % of the samples missing
  imu.erase(imu.begin() + 1000, imu.begin() + 1300);
  expect_bad(imu, "300 samples are missing in 1 gaps");
}

TEST(NoiseIdentification, FewGapsAreAWarning) {
  std::vector<ImuSample> imu = simulate_static_imu(test::euroc_like_static_imu(60.0, 6));
  imu.erase(imu.begin() + 5000, imu.begin() + 5003);
  const NoiseIdentification r = identify_imu_noise(imu, "sim");
  EXPECT_TRUE(any_warning_contains(r, "1 gaps in the time stamps lack 3 samples")) << r.warnings.size();
  EXPECT_NEAR(r.kalibr.update_rate, 200.0, 1e-9);
}

}  // namespace
}  // namespace vic
