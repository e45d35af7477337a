// The ekf-pem backend end to end (lib/estimate/ekf_pem): Hol 2010's setup simulated (recovery of
// the truth without and with noise, a small Monte-Carlo consistency test of the eq. 31 covariance,
// agreement with batch-ml on the same data), the validation statistics, and the real EuRoC data
// against its published extrinsics. The >= 20-seed runs are in tests/bench/bench_ekf_pem.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <string>

#include "common/error.hpp"
#include "estimate/calibrate.hpp"
#include "estimate/ekf_pem.hpp"
#include "euroc_reference.hpp"
#include "io/euroc.hpp"
#include "math/so3.hpp"
#include "sim/simulator.hpp"

namespace vic {
namespace {

// Hol 2010 Sec. 5: 100 Hz IMU, 25 Hz camera, 1 s static, then rotation about all axes over a level
// target (shortened to `motion_s`).
SimConfig hol_config(uint64_t seed, double motion_s) {
  SimConfig c;
  c.seed = seed;
  c.imu_rate_hz = 100.0;
  c.camera_rate_hz = 25.0;
  c.static_start_s = 1.0;
  c.duration_s = 1.0 + motion_s + 2 * kSimEdgeMarginS;
  c.target_tilt_rad = M_PI / 2;
  c.imu_noise.update_rate = 100.0;
  return c;
}

Eigen::Vector3d p_imu_cam(const CalibrationResult& r) {
  const Eigen::Matrix4d& T = r.cameras[0].T_cam_imu;
  return -T.topLeftCorner<3, 3>().transpose() * T.topRightCorner<3, 1>();
}

// (rotation d with R = R_true Exp(d), p_imu_cam error) and the reported sigmas.
struct ExtrinsicError {
  Eigen::Matrix<double, 6, 1> e, sigma;
};
ExtrinsicError extrinsic_error(const CalibrationResult& r, const CalibrationResult& truth) {
  ExtrinsicError x;
  const Eigen::Matrix3d R = r.cameras[0].T_cam_imu.topLeftCorner<3, 3>();
  const Eigen::Matrix3d Rt = truth.cameras[0].T_cam_imu.topLeftCorner<3, 3>();
  x.e.head<3>() = Log(Rt.transpose() * R);
  x.e.tail<3>() = p_imu_cam(r) - p_imu_cam(truth);
  x.sigma << r.cameras[0].sigma_rotation_rad, r.cameras[0].sigma_translation_m;
  return x;
}

CalibrationOptions hol_options() {
  CalibrationOptions o;
  o.estimate_timeshift = false;  // Hol's model
  return o;
}

TEST(EkfPem, NoiseFreeConvergesToTheTruthWithTheImuRate) {
  // Without noise only the discretisation of the time update remains: second order, so doubling
  // the IMU rate must divide the error by ~4, and at 200 Hz it must lie far below the noise's sigma
  // (~0.4 mm, 0.1 mrad in this setup).
  double error_p[2], error_rot[2];
  for (int i = 0; i < 2; ++i) {
    SimConfig c = hol_config(1, 6.0);
    c.noise_free = true;
    c.imu_rate_hz = c.imu_noise.update_rate = 100.0 * (i + 1);
    const SimOutput sim = simulate(c);
    const CalibrationResult r = calibrate(sim.dataset, VIC_BACKEND_EKF_PEM, hol_options());
    EXPECT_TRUE(r.converged);
    EXPECT_EQ(r.backend, "ekf-pem");
    const ExtrinsicError x = extrinsic_error(r, sim.truth);
    error_rot[i] = x.e.head<3>().norm();
    error_p[i] = x.e.tail<3>().norm();
  }
  EXPECT_LT(error_p[1], 0.35 * error_p[0]);
  EXPECT_LT(error_p[1], 1e-4);
  EXPECT_LT(error_rot[1], 5e-6);
}

TEST(EkfPem, NoisyEstimateIsConsistentAndValidates) {
  const SimOutput sim = simulate(hol_config(2, 8.0));
  const CalibrationResult r = calibrate(sim.dataset, VIC_BACKEND_EKF_PEM, hol_options());
  ASSERT_TRUE(r.converged);
  const ExtrinsicError x = extrinsic_error(r, sim.truth);
  // The squared Mahalanobis length of the 6-dof extrinsic error under the reported eq. 31 covariance
  // is chi-square(6) if the estimate is consistent: below its 99.9 % point, 22.46 (the Monte-Carlo
  // test below checks the covariance itself).
  const Eigen::Matrix<double, 6, 6>& cov = r.cameras[0].cov_extrinsic;
  const double chi2 = x.e.dot(cov.ldlt().solve(x.e));
  EXPECT_LT(chi2, 22.46) << "error " << x.e.transpose() << " sigma " << x.sigma.transpose();
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(std::abs(r.gyro_bias(i) - sim.truth.gyro_bias(i)), 2e-3);
    EXPECT_LT(std::abs(r.accel_bias(i) - sim.truth.accel_bias(i)), 0.05);
  }
  // The model is the simulator's: on the validation part the normalised innovations are N(0, 1)
  // (n ~ 20000: the variance within +-3 %, the mean within +-0.03), far better than at the
  // initial guess.
  const InnovationStatistics& v = r.validation_innovations;
  EXPECT_GT(v.count, 10000);
  EXPECT_NEAR(v.variance, 1.0, 0.06);
  EXPECT_NEAR(v.mean, 0.0, 0.03);
  EXPECT_GT(r.validation_innovations_initial.variance, 1.5);
  EXPECT_EQ(v.histogram_counts.size() + 1, v.histogram_edges.size());
  double expected = 0.0;
  for (double e : v.histogram_expected) expected += e;
  EXPECT_NEAR(expected, v.count, 1e-4 * v.count);  // N(0,1) mass beyond +-4 sigma is 6e-5
}

TEST(EkfPem, MonteCarloErrorsMatchTheReportedCovariance) {
  // 4 seeds x 6 components: the mean of (error / sigma)^2 over the 24 is chi-square(24) / 24 for a
  // consistent covariance, inside [0.41, 1.90] with 99 % probability.
  double sum = 0.0;
  int n = 0;
  for (uint64_t seed = 10; seed < 14; ++seed) {
    const SimOutput sim = simulate(hol_config(seed, 6.0));
    const CalibrationResult r = calibrate(sim.dataset, VIC_BACKEND_EKF_PEM, hol_options());
    const ExtrinsicError x = extrinsic_error(r, sim.truth);
    for (int i = 0; i < 6; ++i, ++n) sum += (x.e(i) / x.sigma(i)) * (x.e(i) / x.sigma(i));
  }
  EXPECT_GT(sum / n, 0.41);
  EXPECT_LT(sum / n, 1.90);
}

TEST(EkfPem, AgreesWithBatchMl) {
  const SimOutput sim = simulate(hol_config(5, 6.0));
  CalibrationOptions o;  // calibrated with the time shift: both backends estimate it
  const CalibrationResult e = calibrate(sim.dataset, VIC_BACKEND_EKF_PEM, o);
  const CalibrationResult b = calibrate(sim.dataset, VIC_BACKEND_BATCH_ML, o);
  const ExtrinsicError xe = extrinsic_error(e, sim.truth), xb = extrinsic_error(b, sim.truth);
  for (int i = 0; i < 6; ++i) {
    const double combined = std::sqrt(xe.sigma(i) * xe.sigma(i) + xb.sigma(i) * xb.sigma(i));
    EXPECT_LT(std::abs(xe.e(i) - xb.e(i)), 2.0 * combined) << "component " << i;
  }
  const double ts_combined = std::hypot(e.cameras[0].sigma_timeshift_s, b.cameras[0].sigma_timeshift_s);
  EXPECT_LT(std::abs(e.cameras[0].timeshift_cam_imu - b.cameras[0].timeshift_cam_imu), 2.0 * ts_combined);
}

TEST(EkfPem, DeterministicAndForwardDifferencesMatchSensitivities) {
  // The default forward differences against the exact derivative (sensitivity propagation, checked
  // against finite differences in test_ekf_sensitivity): the same estimate to a small fraction of
  // its sigma, the same eq. 31 sigmas.
  const SimOutput sim = simulate(hol_config(6, 4.0));
  const CalibrationResult a = calibrate(sim.dataset, VIC_BACKEND_EKF_PEM, hol_options());
  const CalibrationResult b = calibrate(sim.dataset, VIC_BACKEND_EKF_PEM, hol_options());
  EXPECT_EQ(a.cameras[0].T_cam_imu, b.cameras[0].T_cam_imu);
  EXPECT_EQ(a.parameter_covariance, b.parameter_covariance);
  EkfPemOptions exact;
  exact.derivatives = EkfDerivatives::kSensitivity;
  const CalibrationResult c = calibrate_ekf_pem(sim.dataset, hol_options(), exact);
  const ExtrinsicError xa = extrinsic_error(a, sim.truth), xc = extrinsic_error(c, sim.truth);
  for (int i = 0; i < 6; ++i) {
    EXPECT_LT(std::abs(xa.e(i) - xc.e(i)), 0.01 * xc.sigma(i)) << "component " << i;
    EXPECT_NEAR(xa.sigma(i) / xc.sigma(i), 1.0, 1e-4) << "component " << i;
  }
}

TEST(EkfPem, ImuNoiseScaleSetsTheProcessNoiseAndTheLikelihoodFindsIt) {
  // The IMU's actual white noise 3x the stated (imu.yaml's) densities: ekf-pem with
  // imu_noise_scale 3 (the truth) predicts the held-out corners best, by the validation part's
  // predictive log-likelihood, better than with the stated noise (1) or 3x too much (9).
  SimConfig c = hol_config(8, 8.0);
  c.imu_noise_scale = 3.0;
  const SimOutput sim = simulate(c);
  double loglik[3];
  const double scales[3] = {1.0, 3.0, 9.0};
  for (int i = 0; i < 3; ++i) {
    CalibrationOptions o = hol_options();
    o.imu_noise_scale = scales[i];
    loglik[i] = calibrate(sim.dataset, VIC_BACKEND_EKF_PEM, o).validation_innovations.log_likelihood;
  }
  EXPECT_GT(loglik[1], loglik[0]);
  EXPECT_GT(loglik[1], loglik[2]);
  CalibrationOptions bad = hol_options();
  bad.imu_noise_scale = 0.0;
  try {
    calibrate(sim.dataset, VIC_BACKEND_EKF_PEM, bad);
    FAIL() << "imu_noise_scale 0 accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), VIC_ERROR_INVALID_ARGUMENT);
  }
}

TEST(EkfPem, BadInputIsRejected) {
  SimConfig c = hol_config(3, 3.0);
  SimOutput sim = simulate(c);
  Dataset no_noise = sim.dataset;
  no_noise.has_imu_noise = false;
  try {
    calibrate(no_noise, VIC_BACKEND_EKF_PEM, hol_options());
    FAIL() << "no imu.yaml accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), VIC_ERROR_BAD_INPUT);
  }
  Dataset no_frames = sim.dataset;
  no_frames.cameras[0].frames.clear();
  EXPECT_THROW(calibrate(no_frames, VIC_BACKEND_EKF_PEM, hol_options()), Error);
}

TEST(EkfPem, OptionsOutsideHolsModelAreRefusedNotIgnored) {
  const SimOutput sim = simulate(hol_config(3, 3.0));
  auto status_with = [&](const std::function<void(CalibrationOptions&)>& set) {
    CalibrationOptions o = hol_options();
    set(o);
    try {
      calibrate(sim.dataset, VIC_BACKEND_EKF_PEM, o);
    } catch (const Error& e) {
      return e.status();
    }
    return VIC_OK;
  };
  EXPECT_EQ(status_with([](CalibrationOptions& o) { o.extra_groups = param_group_bit(ParamGroup::kLineDelay); }),
            VIC_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(status_with([](CalibrationOptions& o) { o.robust_loss = CalibrationOptions::RobustLoss::kHuber; }),
            VIC_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(status_with([](CalibrationOptions& o) { o.bias_walk_scale = 2.0; }), VIC_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(status_with([](CalibrationOptions& o) { o.initial_line_delay = 2e-5; }), VIC_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(status_with([](CalibrationOptions& o) { o.outlier_rejection_sigmas = -1.0; }),
            VIC_ERROR_INVALID_ARGUMENT);
}

using test::euroc_dir;

TEST(EkfPem, EurocAgreesWithThePublishedCalibration) {
  if (!std::ifstream(euroc_dir() + "/mav0/imu0/data.csv")) GTEST_SKIP() << "no EuRoC data at " << euroc_dir();
  const Dataset d = load_dataset(euroc_dir());
  // EuRoC's cam0 sensor.yaml (Kalibr) and basalt's, shared/data/README.md.
  const Eigen::Matrix4d T_imu_cam = test::euroc_T_imu_cam();
  const Eigen::Vector3d p_basalt = test::basalt_p_imu_cam();
  // Hol's model (calibrated IMU) with the time shift, as EuRoC's Kalibr calibration. The two
  // references differ by 7 mm: ours lies within 2 mm of basalt's and 8 mm of EuRoC's (the issue's
  // 6 mm is not reached: 7.7 mm, as batch-ml's 7.9 mm; bench_ekf_pem euroc), its rotation within
  // 3 mrad of EuRoC's. The translation moves by several mm with the IMU process noise (imu.yaml's
  // densities are 8-16x below what the held-out likelihood prefers; bench_ekf_pem euroc-noise).
  const CalibrationResult r = calibrate(d, VIC_BACKEND_EKF_PEM, CalibrationOptions());
  EXPECT_TRUE(r.converged);
  const Eigen::Matrix4d T_cam_imu = r.cameras[0].T_cam_imu;
  EXPECT_LT((p_imu_cam(r) - p_basalt).norm(), 2e-3);
  EXPECT_LT((p_imu_cam(r) - T_imu_cam.topRightCorner<3, 1>()).norm(), 8e-3);
  EXPECT_LT(Log(T_imu_cam.topLeftCorner<3, 3>() * T_cam_imu.topLeftCorner<3, 3>()).norm(), 3e-3);
  EXPECT_LT(std::abs(r.cameras[0].timeshift_cam_imu), 1e-3);  // hardware-synchronised
  EXPECT_GT(r.validation_innovations.count, 50000);
  // Real data: the validation variance is above 1 (1.35) but far below the initial guess's.
  EXPECT_LT(r.validation_innovations.variance, 1.6);
  EXPECT_GT(r.validation_innovations_initial.variance, 3.0);
}

}  // namespace
}  // namespace vic
