// Each effect of the simulator changes the data as conventions.md says, and only that: determinism by
// seed, independent random streams, S_g / T_g / S_a, white-noise and random-walk strengths (measured
// against the noise-free run), pixel noise, outliers, bias instability, the static start, the time
// shift, and the truth that describes it all.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "sim/simulator.hpp"

namespace vic {
namespace {

SimConfig short_config(double duration_s = 10.0) {
  SimConfig c;
  c.duration_s = duration_s;
  return c;
}

bool same_imu(const SimOutput& a, const SimOutput& b) {
  if (a.dataset.imu.size() != b.dataset.imu.size()) return false;
  for (size_t k = 0; k < a.dataset.imu.size(); ++k) {
    const ImuSample &x = a.dataset.imu[k], &y = b.dataset.imu[k];
    if (x.t_ns != y.t_ns || x.gyro != y.gyro || x.accel != y.accel) return false;
  }
  return true;
}

bool same_corners(const SimOutput& a, const SimOutput& b) {
  const std::vector<Frame>&fa = a.dataset.cameras[0].frames, &fb = b.dataset.cameras[0].frames;
  if (fa.size() != fb.size()) return false;
  for (size_t f = 0; f < fa.size(); ++f) {
    if (fa[f].t_ns != fb[f].t_ns || fa[f].observations.size() != fb[f].observations.size()) return false;
    for (size_t i = 0; i < fa[f].observations.size(); ++i) {
      if (fa[f].observations[i].point_id != fb[f].observations[i].point_id ||
          fa[f].observations[i].uv != fb[f].observations[i].uv) {
        return false;
      }
    }
  }
  return true;
}

// Corner errors of `noisy` against the noise-free run of the same geometry.
std::vector<Eigen::Vector2d> corner_errors(const SimOutput& noisy, const SimOutput& exact) {
  std::vector<Eigen::Vector2d> errors;
  const std::vector<Frame>&fn = noisy.dataset.cameras[0].frames, &fe = exact.dataset.cameras[0].frames;
  EXPECT_EQ(fn.size(), fe.size());
  for (size_t f = 0; f < std::min(fn.size(), fe.size()); ++f) {
    EXPECT_EQ(fn[f].observations.size(), fe[f].observations.size());
    for (size_t i = 0; i < std::min(fn[f].observations.size(), fe[f].observations.size()); ++i) {
      errors.push_back(fn[f].observations[i].uv - fe[f].observations[i].uv);
    }
  }
  return errors;
}

double rms(const std::vector<double>& x) {
  double s = 0.0;
  for (double v : x) s += v * v;
  return std::sqrt(s / static_cast<double>(x.size()));
}

TEST(SimEffects, SameSeedSameDataOtherSeedOtherData) {
  SimConfig config = short_config();
  config.outlier_fraction = 0.02;
  config.bias_instability.gyro_sigma = 1e-3;
  const SimOutput a = simulate(config), b = simulate(config);
  EXPECT_TRUE(same_imu(a, b));
  EXPECT_TRUE(same_corners(a, b));
  for (size_t k = 0; k < a.ground_truth.size(); ++k) ASSERT_EQ(a.ground_truth[k].b_g, b.ground_truth[k].b_g);

  config.seed = 2;
  const SimOutput c = simulate(config);
  EXPECT_FALSE(same_imu(a, c));
  EXPECT_FALSE(same_corners(a, c));
  size_t equal_gyro = 0;
  for (size_t k = 0; k < a.dataset.imu.size(); ++k) equal_gyro += a.dataset.imu[k].gyro == c.dataset.imu[k].gyro;
  EXPECT_EQ(equal_gyro, 0u);

  // Without random effects the seed does not matter.
  config.noise_free = true;
  const SimOutput d = simulate(config);
  config.seed = 1;
  EXPECT_TRUE(same_imu(d, simulate(config)));
}

TEST(SimEffects, EffectsDrawFromIndependentStreams) {
  const SimConfig base = short_config();
  const SimOutput reference = simulate(base);

  SimConfig with_outliers = base;
  with_outliers.outlier_fraction = 0.1;
  EXPECT_TRUE(same_imu(reference, simulate(with_outliers)));

  // The same pixel-noise draws, scaled.
  SimConfig exact = base, louder = base;
  exact.noise_free = true;
  louder.pixel_noise_px = 0.5;
  const SimOutput exact_out = simulate(exact), louder_out = simulate(louder);
  EXPECT_TRUE(same_imu(reference, louder_out));
  const std::vector<Eigen::Vector2d> e03 = corner_errors(reference, exact_out);
  const std::vector<Eigen::Vector2d> e05 = corner_errors(louder_out, exact_out);
  ASSERT_EQ(e03.size(), e05.size());
  for (size_t i = 0; i < e03.size(); ++i) ASSERT_LT((e05[i] - e03[i] * (0.5 / 0.3)).norm(), 1e-9);

  // Bias instability adds its own process: the white noise and random walk stay as they were.
  SimConfig unstable = base;
  unstable.bias_instability.accel_sigma = 0.01;
  const SimOutput unstable_out = simulate(unstable);
  EXPECT_TRUE(same_corners(reference, unstable_out));
  for (size_t k = 0; k < reference.dataset.imu.size(); ++k) {
    const Eigen::Vector3d d_accel = unstable_out.dataset.imu[k].accel - reference.dataset.imu[k].accel;
    const Eigen::Vector3d d_bias = unstable_out.ground_truth[k].b_a - reference.ground_truth[k].b_a;
    ASSERT_LT((d_accel - d_bias).norm(), 1e-12);
    ASSERT_EQ(unstable_out.dataset.imu[k].gyro, reference.dataset.imu[k].gyro);
  }
}

TEST(SimEffects, ScaleMisalignmentAndGSensitivityEnterAsTheImuModelSays) {
  SimConfig config = short_config(5.0);
  config.noise_free = true;
  const SimOutput ideal = simulate(config);
  EXPECT_EQ(ideal.truth.imu_model, VIC_IMU_CALIBRATED);

  SimConfig scaled = config;
  scaled.S_g << 1.02, 0.0, 0.0, 0.003, 0.97, 0.0, -0.002, 0.004, 1.01;
  scaled.S_a << 0.99, 0.002, -0.003, 0.001, 1.02, 0.004, 0.002, -0.001, 1.03;
  const SimOutput s = simulate(scaled);
  EXPECT_EQ(s.truth.imu_model, VIC_IMU_SCALE_MISALIGNMENT);
  SimConfig sensitive = config;
  sensitive.T_g << 2e-3, -1e-3, 5e-4, 0.0, 1e-3, 0.0, 3e-4, 0.0, -2e-3;
  const SimOutput t = simulate(sensitive);
  EXPECT_EQ(t.truth.imu_model, VIC_IMU_SCALE_MISALIGNMENT_GSENS);

  const Eigen::Vector3d b_g = config.gyro_bias, b_a = config.accel_bias;
  for (size_t k = 0; k < ideal.dataset.imu.size(); ++k) {
    const Eigen::Vector3d w_B = ideal.dataset.imu[k].gyro - b_g;   // ideal: gyro = w_B + b_g
    const Eigen::Vector3d a_B = ideal.dataset.imu[k].accel - b_a;  // ideal: accel = a_B + b_a
    ASSERT_LT((s.dataset.imu[k].gyro - (scaled.S_g * w_B + b_g)).norm(), 1e-12);
    ASSERT_LT((s.dataset.imu[k].accel - (scaled.S_a * a_B + b_a)).norm(), 1e-12);
    ASSERT_LT((t.dataset.imu[k].gyro - (w_B + sensitive.T_g * a_B + b_g)).norm(), 1e-12);
    ASSERT_EQ(t.dataset.imu[k].accel, ideal.dataset.imu[k].accel);
  }
}

TEST(SimEffects, ImuNoiseScaleSetsTheActualNoiseStrengths) {
  SimConfig exact = short_config(20.0);
  exact.noise_free = true;
  const SimOutput exact_out = simulate(exact);
  for (const double scale : {1.0, 3.0}) {
    SCOPED_TRACE("imu_noise_scale = " + std::to_string(scale));
    SimConfig config = short_config(20.0);
    config.imu_noise_scale = scale;
    const SimOutput out = simulate(config);
    std::vector<double> gyro_noise, accel_noise, gyro_walk, accel_walk;
    for (size_t k = 0; k < out.dataset.imu.size(); ++k) {
      // Measurement minus the noise-free measurement minus the bias change: the white noise.
      const Eigen::Vector3d n_g = out.dataset.imu[k].gyro - exact_out.dataset.imu[k].gyro -
                                  (out.ground_truth[k].b_g - exact_out.ground_truth[k].b_g);
      const Eigen::Vector3d n_a = out.dataset.imu[k].accel - exact_out.dataset.imu[k].accel -
                                  (out.ground_truth[k].b_a - exact_out.ground_truth[k].b_a);
      for (int i = 0; i < 3; ++i) gyro_noise.push_back(n_g[i]), accel_noise.push_back(n_a[i]);
      if (k == 0) continue;
      const Eigen::Vector3d db_g = out.ground_truth[k].b_g - out.ground_truth[k - 1].b_g;
      const Eigen::Vector3d db_a = out.ground_truth[k].b_a - out.ground_truth[k - 1].b_a;
      for (int i = 0; i < 3; ++i) gyro_walk.push_back(db_g[i]), accel_walk.push_back(db_a[i]);
    }
    const ImuNoise& stated = out.dataset.imu_noise;  // the written imu.yaml: not scaled
    EXPECT_EQ(stated.gyroscope_noise_density, 1.6968e-04);
    const double rate = 200.0, dt = 1.0 / rate;
    // Discrete std = density x sqrt(rate); random walk step std = random_walk x sqrt(dt).
    EXPECT_NEAR(rms(gyro_noise) / (scale * stated.gyroscope_noise_density * std::sqrt(rate)), 1.0, 0.03);
    EXPECT_NEAR(rms(accel_noise) / (scale * stated.accelerometer_noise_density * std::sqrt(rate)), 1.0, 0.03);
    EXPECT_NEAR(rms(gyro_walk) / (scale * stated.gyroscope_random_walk * std::sqrt(dt)), 1.0, 0.03);
    EXPECT_NEAR(rms(accel_walk) / (scale * stated.accelerometer_random_walk * std::sqrt(dt)), 1.0, 0.03);
  }
}

TEST(SimEffects, PixelNoiseAndOutliers) {
  SimConfig exact = short_config(10.0);
  exact.noise_free = true;
  const SimOutput exact_out = simulate(exact);
  EXPECT_EQ(exact_out.truth.reprojection_rms_px, 0.0);

  SimConfig config = short_config(10.0);
  const SimOutput noisy = simulate(config);
  std::vector<double> components;
  for (const Eigen::Vector2d& e : corner_errors(noisy, exact_out)) {
    components.push_back(e.x());
    components.push_back(e.y());
  }
  EXPECT_NEAR(rms(components), 0.3, 0.3 * 0.02);
  EXPECT_NEAR(noisy.truth.reprojection_rms_px, rms(components), 1e-12);

  config.outlier_fraction = 0.05;
  config.outlier_magnitude_px = 20.0;
  const SimOutput with_outliers = simulate(config);
  const std::vector<Eigen::Vector2d> errors = corner_errors(with_outliers, exact_out);
  size_t outliers = 0;
  for (const Eigen::Vector2d& e : errors) {
    if (e.norm() < 3.0) continue;  // 10 sigma of the pixel noise
    ++outliers;
    EXPECT_LE(e.norm(), 20.0 + 1e-9);
  }
  const double fraction = static_cast<double>(outliers) / errors.size();
  const double sigma = std::sqrt(0.05 * 0.95 / errors.size());
  EXPECT_NEAR(fraction, 0.05, 4.0 * sigma);
  EXPECT_GT(with_outliers.truth.reprojection_rms_px, 2.0);
}

TEST(SimEffects, BiasInstabilityIsAGaussMarkovProcess) {
  SimConfig config = short_config(60.0);
  config.camera_rate_hz = 2.0;
  const SimOutput stable = simulate(config);
  const double tau = 0.5, sigma = 2e-3;
  config.bias_instability.gyro_sigma = sigma;
  config.bias_instability.gyro_correlation_time_s = tau;
  const SimOutput unstable = simulate(config);
  // Same seed: the random walk is the same, so the bias difference is the instability beta.
  const double phi = std::exp(-(1.0 / 200.0) / tau);
  std::vector<double> beta, innovation;
  double cross = 0.0, beta_sq = 0.0;
  for (size_t k = 0; k + 1 < stable.ground_truth.size(); ++k) {
    const Eigen::Vector3d b0 = unstable.ground_truth[k].b_g - stable.ground_truth[k].b_g;
    const Eigen::Vector3d b1 = unstable.ground_truth[k + 1].b_g - stable.ground_truth[k + 1].b_g;
    for (int i = 0; i < 3; ++i) {
      beta.push_back(b0[i]);
      const double e = b1[i] - phi * b0[i];
      innovation.push_back(e);
      cross += e * b0[i];
      beta_sq += b0[i] * b0[i];
    }
  }
  // beta_{k+1} = phi beta_k + sigma sqrt(1 - phi^2) n: innovation std, innovations uncorrelated with
  // beta_k (a random walk, phi = 1, would leave -(1 - phi) beta_k in them), stationary std sigma.
  EXPECT_NEAR(rms(innovation) / (sigma * std::sqrt(1.0 - phi * phi)), 1.0, 0.03);
  const double correlation = cross / std::sqrt(beta_sq) / (rms(innovation) * std::sqrt(innovation.size()));
  EXPECT_LT(std::abs(correlation), 4.0 / std::sqrt(innovation.size()));
  EXPECT_NEAR(rms(beta) / sigma, 1.0, 0.25);
  // Accel untouched.
  for (size_t k = 0; k < stable.ground_truth.size(); ++k) {
    ASSERT_EQ(unstable.ground_truth[k].b_a, stable.ground_truth[k].b_a);
  }
}

TEST(SimEffects, StaticStartMeasuresOnlyGravityAndBiases) {
  SimConfig config = short_config(4.0);
  config.noise_free = true;
  config.static_start_s = 1.5;
  const SimOutput out = simulate(config);
  size_t at_rest = 0;
  for (const ImuSample& s : out.dataset.imu) {
    if (sim_time_s(s.t_ns) > 1.5) break;
    ++at_rest;
    EXPECT_EQ(s.gyro, config.gyro_bias);
    EXPECT_NEAR((s.accel - config.accel_bias).norm(), config.gravity, 1e-12);
  }
  EXPECT_EQ(at_rest, 301u);
  // At rest the accelerometer sees -g_W in B: the IMU's x axis points up (EuRoC's mounting).
  EXPECT_GT(out.dataset.imu[0].accel.x(), 9.5);
  EXPECT_GT(out.dataset.imu.back().gyro.norm(), 0.05);
}

TEST(SimEffects, TimeShiftMovesOnlyTheCameraStamps) {
  SimConfig config = short_config(5.0);
  config.noise_free = true;
  const SimOutput zero = simulate(config);
  config.timeshift_cam_imu = 0.0123;
  const SimOutput shifted = simulate(config);
  EXPECT_TRUE(same_imu(zero, shifted));
  const std::vector<Frame>&a = zero.dataset.cameras[0].frames, &b = shifted.dataset.cameras[0].frames;
  ASSERT_EQ(a.size(), b.size());
  for (size_t f = 0; f < a.size(); ++f) {
    EXPECT_EQ(a[f].t_ns - b[f].t_ns, 12300000);  // the camera stamps its exposures 12.3 ms earlier
    ASSERT_EQ(a[f].observations.size(), b[f].observations.size());
    for (size_t i = 0; i < a[f].observations.size(); ++i) {
      EXPECT_LT((a[f].observations[i].uv - b[f].observations[i].uv).norm(), 1e-6);
    }
  }
}

TEST(SimEffects, TruthDescribesTheSimulation) {
  SimConfig config = short_config(5.0);
  config.timeshift_cam_imu = -0.004;
  config.line_delay = 2e-5;
  const SimOutput out = simulate(config);
  const CalibrationResult& truth = out.truth;
  EXPECT_EQ(truth.backend, "truth");
  ASSERT_EQ(truth.cameras.size(), 1u);
  EXPECT_EQ(truth.cameras[0].T_cam_imu, config.T_cam_imu);
  EXPECT_EQ(truth.cameras[0].timeshift_cam_imu, -0.004);
  ASSERT_TRUE(truth.cameras[0].line_delay.has_value());
  EXPECT_EQ(*truth.cameras[0].line_delay, 2e-5);
  // gravity_target = R_T_W g_W.
  const Eigen::Vector3d g_T = out.T_W_T.topLeftCorner<3, 3>().transpose() * Eigen::Vector3d(0, 0, -9.81);
  EXPECT_LT((truth.gravity_target - g_T).norm(), 1e-12);
  EXPECT_NEAR(truth.gravity_target.norm(), 9.81, 1e-12);
  // Biases: means over the dataset's samples.
  Eigen::Vector3d mean_b_g = Eigen::Vector3d::Zero(), mean_b_a = Eigen::Vector3d::Zero();
  for (const GroundTruthState& s : out.ground_truth) mean_b_g += s.b_g, mean_b_a += s.b_a;
  mean_b_g /= out.ground_truth.size();
  mean_b_a /= out.ground_truth.size();
  EXPECT_LT((truth.gyro_bias - mean_b_g).norm(), 1e-15);
  EXPECT_LT((truth.accel_bias - mean_b_a).norm(), 1e-15);
  EXPECT_LT((truth.gyro_bias - config.gyro_bias).norm(), 1e-3);
  // The dataset states the configured noise at the IMU's rate.
  EXPECT_TRUE(out.dataset.has_imu_noise);
  EXPECT_EQ(out.dataset.imu_noise.update_rate, 200.0);
  EXPECT_EQ(out.dataset.imu_noise.accelerometer_random_walk, 3.0e-3);
  EXPECT_TRUE(out.dataset.has_target);
  // Ground truth at every IMU stamp, unit quaternions.
  ASSERT_EQ(out.ground_truth.size(), out.dataset.imu.size());
  for (size_t k = 0; k < out.ground_truth.size(); ++k) {
    ASSERT_EQ(out.ground_truth[k].t_ns, out.dataset.imu[k].t_ns);
    ASSERT_NEAR(out.ground_truth[k].q_W_B.norm(), 1.0, 1e-14);
  }
}

}  // namespace
}  // namespace vic
