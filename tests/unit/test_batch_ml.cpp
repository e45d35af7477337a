// The batch-ml backend end to end (lib/estimate/batch_ml): simulated truth without and with noise,
// a small Monte-Carlo consistency test of the reported covariance, observability failures, bad
// input, fixed groups, determinism, and the real EuRoC data against its published references.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>

#include "common/error.hpp"
#include "estimate/calibrate.hpp"
#include "io/euroc.hpp"
#include "math/so3.hpp"
#include "euroc_reference.hpp"
#include "mpu9150_setup.hpp"
#include "sim/simulator.hpp"

namespace vic {
namespace {

using test::euroc_dir;
using test::mpu9150_config;

// Errors of (rotation d with R = R_true Exp(d), p_imu_cam, timeshift) and their reported covariance.
struct ExtrinsicError {
  Eigen::Matrix<double, 7, 1> e;
  Eigen::Matrix<double, 7, 7> cov;
};

int param_index(const CalibrationResult& r, const std::string& name) {
  for (size_t i = 0; i < r.parameter_names.size(); ++i) {
    if (r.parameter_names[i] == name) return static_cast<int>(i);
  }
  return -1;
}

ExtrinsicError extrinsic_error(const CalibrationResult& r, const CalibrationResult& truth) {
  const Eigen::Matrix4d& T = r.cameras[0].T_cam_imu;
  const Eigen::Matrix4d& Tt = truth.cameras[0].T_cam_imu;
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>(), Rt = Tt.topLeftCorner<3, 3>();
  ExtrinsicError x;
  x.e.head<3>() = Log(Rt.transpose() * R);
  x.e.segment<3>(3) = -R.transpose() * T.topRightCorner<3, 1>() + Rt.transpose() * Tt.topRightCorner<3, 1>();
  x.e(6) = r.cameras[0].timeshift_cam_imu - truth.cameras[0].timeshift_cam_imu;
  const char* names[7] = {"extrinsic_rotation[0]",    "extrinsic_rotation[1]",    "extrinsic_rotation[2]",
                          "extrinsic_translation[0]", "extrinsic_translation[1]", "extrinsic_translation[2]",
                          "timeshift[0]"};
  for (int i = 0; i < 7; ++i) {
    for (int j = 0; j < 7; ++j) {
      const int a = param_index(r, names[i]), b = param_index(r, names[j]);
      x.cov(i, j) = a >= 0 && b >= 0 ? r.parameter_covariance(a, b) : 0.0;
    }
  }
  return x;
}

CalibrationOptions gsens_options() {
  CalibrationOptions o;
  o.imu_model = VIC_IMU_SCALE_MISALIGNMENT_GSENS;
  return o;
}

TEST(BatchMl, NoiseFreeRecoversTheTruth) {
  SimConfig c = mpu9150_config(1, 8.0);
  c.noise_free = true;
  const SimOutput sim = simulate(c);
  const CalibrationResult r = calibrate(sim.dataset, VIC_BACKEND_BATCH_ML, gsens_options());
  ASSERT_TRUE(r.converged);
  const ExtrinsicError x = extrinsic_error(r, sim.truth);
  // Without noise the error is the IMU integration's discretisation alone (O(h^2), ~1e-5 m at
  // 400 Hz): far below the sigma the stated noise would give.
  for (int i = 0; i < 7; ++i) EXPECT_LT(std::abs(x.e(i)), 0.1 * std::sqrt(x.cov(i, i))) << "component " << i;
  EXPECT_LT((r.imu.S_g - sim.truth.imu.S_g).cwiseAbs().maxCoeff(), 0.1 * r.sigma_S_g.maxCoeff());
  EXPECT_LT((r.imu.S_a - sim.truth.imu.S_a).cwiseAbs().maxCoeff(), 0.1 * r.sigma_S_a.maxCoeff());
  EXPECT_LT((r.imu.T_g - sim.truth.imu.T_g).cwiseAbs().maxCoeff(), 0.1 * r.sigma_T_g.maxCoeff());
  EXPECT_LT(Log(Eigen::Quaterniond::FromTwoVectors(r.gravity_target, sim.truth.gravity_target).toRotationMatrix()).norm(),
            1e-4);
}

TEST(BatchMl, NoisyEstimateIsWithinThreeSigma) {
  const SimOutput sim = simulate(mpu9150_config(2, 12.0));
  const CalibrationResult r = calibrate(sim.dataset, VIC_BACKEND_BATCH_ML, gsens_options());
  ASSERT_TRUE(r.converged);
  const ExtrinsicError x = extrinsic_error(r, sim.truth);
  for (int i = 0; i < 7; ++i) EXPECT_LT(std::abs(x.e(i)), 3.0 * std::sqrt(x.cov(i, i))) << "component " << i;
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) {
      if (b <= a) EXPECT_LT(std::abs(r.imu.S_g(a, b) - sim.truth.imu.S_g(a, b)), 3.5 * r.sigma_S_g(a, b));
      EXPECT_LT(std::abs(r.imu.S_a(a, b) - sim.truth.imu.S_a(a, b)), 3.5 * r.sigma_S_a(a, b));
      EXPECT_LT(std::abs(r.imu.T_g(a, b) - sim.truth.imu.T_g(a, b)), 3.5 * r.sigma_T_g(a, b));
    }
  }
  // The noise model is the simulator's: the normalised cost is ~1 (dof ~ 60000: +-0.6 %).
  EXPECT_NEAR(r.normalized_cost, 1.0, 0.03);
  EXPECT_NEAR(r.pixel_sigma_px, 0.3, 0.01);
  EXPECT_EQ(r.cameras[0].sigma_rotation_rad(0), std::sqrt(r.cameras[0].cov_extrinsic(0, 0)));
}

TEST(BatchMl, MonteCarloCovarianceIsConsistent) {
  // 16 seeds of 10 s: per seed d^2 = e^T C^-1 e over (rotation, translation, shift) is chi-square
  // with 7 dof if the reported covariance C is right, so their sum is chi-square(112): mean 112,
  // sd 15. [112 - 3.5 sd, 112 + 3.5 sd] fails when the covariance is off by ~+-40 % in variance.
  const int seeds = 16;
  double d2 = 0.0;
  Eigen::Matrix<double, 7, 1> mean_z = Eigen::Matrix<double, 7, 1>::Zero();
  for (int s = 0; s < seeds; ++s) {
    const SimOutput sim = simulate(mpu9150_config(100 + s, 10.0));
    const CalibrationResult r = calibrate(sim.dataset, VIC_BACKEND_BATCH_ML, gsens_options());
    const ExtrinsicError x = extrinsic_error(r, sim.truth);
    d2 += x.e.dot(x.cov.ldlt().solve(x.e));
    mean_z += x.e.cwiseQuotient(x.cov.diagonal().cwiseSqrt()) / seeds;
  }
  EXPECT_GT(d2, 112.0 - 3.5 * 15.0);
  EXPECT_LT(d2, 112.0 + 3.5 * 15.0);
  // No bias: each component's mean normalised error is N(0, 1/16) -> within 3.5 / 4.
  for (int i = 0; i < 7; ++i) EXPECT_LT(std::abs(mean_z(i)), 3.5 / std::sqrt(seeds)) << "component " << i;
}

TEST(BatchMl, NoRotationIsNotObservableAndNamesTheGroup) {
  SimConfig c = mpu9150_config(3, 8.0);
  c.trajectory.rotation_amplitude_rad.setZero();
  const SimOutput sim = simulate(c);
  try {
    calibrate(sim.dataset, VIC_BACKEND_BATCH_ML, CalibrationOptions());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), VIC_ERROR_NOT_OBSERVABLE);
    EXPECT_NE(std::string(e.what()).find("timeshift"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("rotate"), std::string::npos) << e.what();
  }
  // With the shift, the rotation and the target tilt held at the truth, the lever arm is what the
  // motion cannot give.
  CalibrationOptions o;
  o.estimate_timeshift = false;
  o.initial_timeshift = c.timeshift_cam_imu;
  o.initial_T_cam_imu = sim.truth.cameras[0].T_cam_imu;
  o.fixed_groups = param_group_bit(ParamGroup::kExtrinsicRotation) | param_group_bit(ParamGroup::kGravityDirection);
  try {
    calibrate(sim.dataset, VIC_BACKEND_BATCH_ML, o);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), VIC_ERROR_NOT_OBSERVABLE);
    EXPECT_NE(std::string(e.what()).find("extrinsic_translation is not observable"), std::string::npos) << e.what();
  }
}

TEST(BatchMl, RotationAboutOneAxisLeavesTheTranslationAlongItUndetermined) {
  SimConfig c = mpu9150_config(4, 8.0);
  c.trajectory.rotation_amplitude_rad = Eigen::Vector3d(0.0, 0.4, 0.0);  // pan about the camera's y
  const SimOutput sim = simulate(c);
  CalibrationOptions o;
  o.initial_T_cam_imu = sim.truth.cameras[0].T_cam_imu;
  try {
    calibrate(sim.dataset, VIC_BACKEND_BATCH_ML, o);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), VIC_ERROR_NOT_OBSERVABLE);
    const std::string m = e.what();
    EXPECT_NE(m.find("extrinsic_translation is not observable"), std::string::npos) << m;
    // The camera's y axis in the IMU frame.
    const Eigen::Vector3d axis_B = sim.truth.cameras[0].T_cam_imu.topLeftCorner<3, 3>().transpose() * Eigen::Vector3d::UnitY();
    int big;
    axis_B.cwiseAbs().maxCoeff(&big);
    EXPECT_NE(m.find(big == 0 ? "(1, " : big == 1 ? ", 1, " : ", 1)"), std::string::npos) << m;
  }
}

class BatchMlBadInput : public ::testing::Test {
 protected:
  void SetUp() override { sim_ = simulate(mpu9150_config(5, 6.0)); }
  // The status and message of calibrating d.
  std::pair<vic_status, std::string> run(const Dataset& d) {
    try {
      calibrate(d, VIC_BACKEND_BATCH_ML, CalibrationOptions());
    } catch (const Error& e) {
      return {e.status(), e.what()};
    }
    return {VIC_OK, ""};
  }
  SimOutput sim_;
};

TEST_F(BatchMlBadInput, TargetNeverSeen) {
  Dataset d = sim_.dataset;
  d.cameras[0].frames.clear();
  const auto [status, message] = run(d);
  EXPECT_EQ(status, VIC_ERROR_BAD_INPUT);
  EXPECT_NE(message.find("never seen"), std::string::npos) << message;
}

TEST_F(BatchMlBadInput, ImuNotCoveringTheFrames) {
  Dataset d = sim_.dataset;
  for (ImuSample& s : d.imu) s.t_ns += 1000 * 1000000000LL;
  auto [status, message] = run(d);
  EXPECT_EQ(status, VIC_ERROR_BAD_INPUT);
  EXPECT_NE(message.find("do not cover"), std::string::npos) << message;
  // Covering only the first quarter of the frames.
  d = sim_.dataset;
  d.imu.resize(d.imu.size() / 4);
  std::tie(status, message) = run(d);
  EXPECT_EQ(status, VIC_ERROR_BAD_INPUT);
  EXPECT_NE(message.find("covers only"), std::string::npos) << message;
}

TEST_F(BatchMlBadInput, OneHourGapInTheImu) {
  Dataset d = sim_.dataset;
  for (size_t i = d.imu.size() / 2; i < d.imu.size(); ++i) d.imu[i].t_ns += 3600 * 1000000000LL;
  const auto [status, message] = run(d);
  EXPECT_EQ(status, VIC_ERROR_BAD_INPUT);
  EXPECT_NE(message.find("gap of 3600 s"), std::string::npos) << message;
}

TEST_F(BatchMlBadInput, MissingOrZeroImuNoise) {
  Dataset d = sim_.dataset;
  d.has_imu_noise = false;
  EXPECT_EQ(run(d).first, VIC_ERROR_BAD_INPUT);
  d.has_imu_noise = true;
  d.imu_noise.accelerometer_random_walk = 0.0;
  EXPECT_EQ(run(d).first, VIC_ERROR_BAD_INPUT);
}

TEST_F(BatchMlBadInput, StaticSensor) {
  SimConfig c = mpu9150_config(6, 6.0);
  c.trajectory.type = TrajectoryType::kStatic;
  const auto [status, message] = run(simulate(c).dataset);
  EXPECT_EQ(status, VIC_ERROR_NOT_OBSERVABLE);
  EXPECT_NE(message.find("rotate"), std::string::npos) << message;
}

TEST(BatchMl, FixedGroupsKeepTheirValues) {
  const SimOutput sim = simulate(mpu9150_config(7, 8.0));
  CalibrationOptions o;
  o.initial_T_cam_imu = sim.truth.cameras[0].T_cam_imu;
  o.fixed_groups = param_group_bit(ParamGroup::kExtrinsicTranslation);
  o.estimate_timeshift = false;
  const CalibrationResult r = calibrate(sim.dataset, VIC_BACKEND_BATCH_ML, o);
  const Eigen::Matrix4d& T = r.cameras[0].T_cam_imu;
  const Eigen::Matrix4d& Tt = sim.truth.cameras[0].T_cam_imu;
  const Eigen::Vector3d p = -T.topLeftCorner<3, 3>().transpose() * T.topRightCorner<3, 1>();
  const Eigen::Vector3d pt = -Tt.topLeftCorner<3, 3>().transpose() * Tt.topRightCorner<3, 1>();
  EXPECT_LT((p - pt).norm(), 1e-12);
  EXPECT_EQ(r.cameras[0].timeshift_cam_imu, 0.0);
  EXPECT_EQ(r.cameras[0].sigma_translation_m, Eigen::Vector3d::Zero());
  EXPECT_EQ(r.cameras[0].sigma_timeshift_s, 0.0);
  EXPECT_FALSE(r.observability[static_cast<int>(ParamGroup::kExtrinsicTranslation)].estimated);
  EXPECT_TRUE(r.observability[static_cast<int>(ParamGroup::kExtrinsicRotation)].estimated);
  EXPECT_TRUE(r.observability[static_cast<int>(ParamGroup::kExtrinsicRotation)].observable);
  EXPECT_EQ(r.imu.S_g, Eigen::Matrix3d::Identity());  // the calibrated model
}

TEST(BatchMl, Deterministic) {
  const SimOutput sim = simulate(mpu9150_config(8, 6.0));
  const CalibrationResult a = calibrate(sim.dataset, VIC_BACKEND_BATCH_ML, gsens_options());
  const CalibrationResult b = calibrate(sim.dataset, VIC_BACKEND_BATCH_ML, gsens_options());
  EXPECT_EQ(a.cameras[0].T_cam_imu, b.cameras[0].T_cam_imu);
  EXPECT_EQ(a.cameras[0].timeshift_cam_imu, b.cameras[0].timeshift_cam_imu);
  EXPECT_EQ(a.parameter_covariance, b.parameter_covariance);
  EXPECT_EQ(a.imu.T_g, b.imu.T_g);
}

TEST(BatchMl, ReportedStatisticsAreThoseOfTheReturnedEstimate) {
  // The residual statistics recomputed from the returned estimate: the corners projected here from
  // the returned frame states, extrinsics and camera (global shutter: the state is the frame's
  // pose), the inertial cost parts from the per-interval details (evaluated at the returned
  // estimate). A statistic of any earlier iterate differs from these by far more than rounding.
  const SimOutput sim = simulate(mpu9150_config(4, 8.0));
  CalibrationOptions o = gsens_options();
  o.keep_residual_details = true;
  const CalibrationResult r = calibrate(sim.dataset, VIC_BACKEND_BATCH_ML, o);
  ASSERT_TRUE(r.converged);
  ASSERT_TRUE(r.details.has_value());
  const ResidualDetails& d = *r.details;
  ASSERT_FALSE(d.corners.empty());
  const Eigen::Matrix4d& T_cam_imu = r.cameras[0].T_cam_imu;
  const Eigen::Matrix3d R_C_B = T_cam_imu.topLeftCorner<3, 3>();
  const Eigen::Vector3d p_C_B = T_cam_imu.topRightCorner<3, 1>();
  const std::vector<Frame>& frames = sim.dataset.cameras[0].frames;
  double sum_sq_px = 0.0;
  size_t k_data = 0;
  for (const CornerResidual& c : d.corners) {
    const FrameStateEstimate& f = d.frames[c.frame];
    while (k_data < frames.size() && frames[k_data].t_ns != f.t_ns) ++k_data;
    ASSERT_LT(k_data, frames.size());
    const Observation* obs = nullptr;
    for (const Observation& ob : frames[k_data].observations) {
      if (ob.point_id == c.point_id) obs = &ob;
    }
    ASSERT_NE(obs, nullptr);
    // p_W = R_W_T p_T; p_B = R_W_B^T (p_W - p_W_B); p_C = R_C_B p_B + p_C_B.
    const Eigen::Vector3d p_B = f.R_W_B.transpose() * (d.R_W_T * obs->p_T - f.p_W_B);
    Eigen::Vector2d uv;
    ASSERT_TRUE(r.cameras[0].camera->project(R_C_B * p_B + p_C_B, &uv));
    sum_sq_px += (uv - obs->uv).squaredNorm();
  }
  const double rows = 2.0 * static_cast<double>(d.corners.size());
  const double rms_px = std::sqrt(sum_sq_px / rows);
  EXPECT_NEAR(r.reprojection_rms_px, rms_px, 1e-10 * rms_px);
  EXPECT_NEAR(r.visual_normalized_cost, sum_sq_px / (r.pixel_sigma_px * r.pixel_sigma_px) / rows,
              1e-10 * r.visual_normalized_cost);
  double gyro = 0.0, accel = 0.0, gyro_walk = 0.0, accel_walk = 0.0;
  for (const ImuIntervalResidual& i : d.imu_intervals) {
    gyro += i.gyro_white.squaredNorm();
    accel += i.accel_white.squaredNorm();
    gyro_walk += i.gyro_bias_walk.squaredNorm();
    accel_walk += i.accel_bias_walk.squaredNorm();
  }
  EXPECT_NEAR(r.cost_parts.gyro_white, gyro, 1e-10 * gyro);
  EXPECT_NEAR(r.cost_parts.accel_white, accel, 1e-10 * accel);
  EXPECT_NEAR(r.cost_parts.gyro_bias_walk, gyro_walk, 1e-10 * gyro_walk);
  EXPECT_NEAR(r.cost_parts.accel_bias_walk, accel_walk, 1e-10 * accel_walk);
  const double inertial = gyro + accel + gyro_walk + accel_walk;
  EXPECT_NEAR(r.imu_residuals.normalized_cost, inertial / (15.0 * static_cast<double>(d.imu_intervals.size())),
              1e-10 * r.imu_residuals.normalized_cost);
  // dof = rows - 15 per frame state - the estimated parameters.
  const double dof = rows + 15.0 * static_cast<double>(d.imu_intervals.size()) -
                     15.0 * static_cast<double>(d.frames.size()) - static_cast<double>(r.parameter_names.size());
  const double cost = sum_sq_px / (r.pixel_sigma_px * r.pixel_sigma_px) + inertial;
  EXPECT_NEAR(r.normalized_cost, cost / dof, 1e-10 * r.normalized_cost);
}

TEST(BatchMl, LevenbergMarquardtRecoversFromAPoorStart) {
  // A start 1.2 rad and 9 cm away from the truth: the first Gauss-Newton steps overshoot, the
  // damping takes over, and the estimate reaches the same minimum as from the initialisation.
  const SimOutput sim = simulate(mpu9150_config(10, 8.0));
  const CalibrationResult from_init = calibrate(sim.dataset, VIC_BACKEND_BATCH_ML, CalibrationOptions());
  CalibrationOptions o;
  Eigen::Matrix4d T = sim.truth.cameras[0].T_cam_imu;
  T.topLeftCorner<3, 3>() = T.topLeftCorner<3, 3>() * Exp(Eigen::Vector3d(1.0, -1.0, 0.5) * 0.7);
  T.topRightCorner<3, 1>() += Eigen::Vector3d(0.05, -0.05, 0.05);
  o.initial_T_cam_imu = T;
  const CalibrationResult from_far = calibrate(sim.dataset, VIC_BACKEND_BATCH_ML, o);
  EXPECT_TRUE(from_far.converged);
  EXPECT_GT(from_far.iterations, from_init.iterations);
  const ExtrinsicError a = extrinsic_error(from_init, sim.truth), b = extrinsic_error(from_far, sim.truth);
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(a.e(i), b.e(i), 0.01 * std::sqrt(a.cov(i, i))) << "component " << i;
}

TEST(BatchMl, SolversAgree) {
  const SimOutput sim = simulate(mpu9150_config(9, 6.0));
  CalibrationOptions o = gsens_options();
  const CalibrationResult a = calibrate(sim.dataset, VIC_BACKEND_BATCH_ML, o);
  o.batch_solver = BatchSolverMethod::kCholmod;
  const CalibrationResult b = calibrate(sim.dataset, VIC_BACKEND_BATCH_ML, o);
  const ExtrinsicError ea = extrinsic_error(a, sim.truth), eb = extrinsic_error(b, sim.truth);
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(ea.e(i), eb.e(i), 1e-6 * std::sqrt(ea.cov(i, i))) << "component " << i;
  EXPECT_NEAR(a.cameras[0].sigma_translation_m(0), b.cameras[0].sigma_translation_m(0), 1e-6 * a.cameras[0].sigma_translation_m(0));
}

TEST(BatchMl, EurocAgreesWithThePublishedCalibrations) {
  if (!std::ifstream(euroc_dir() + "/mav0/imu0/data.csv")) GTEST_SKIP() << "no EuRoC data at " << euroc_dir();
  const Dataset d = load_dataset(euroc_dir());
  // The references (shared/data/README.md): EuRoC's cam0 sensor.yaml (Kalibr) and basalt's.
  const Eigen::Matrix4d T_imu_cam = test::euroc_T_imu_cam();
  const Eigen::Vector3d p_euroc = T_imu_cam.topRightCorner<3, 1>();
  const Eigen::Vector3d p_basalt = test::basalt_p_imu_cam();
  for (vic_imu_model model : {VIC_IMU_CALIBRATED, VIC_IMU_SCALE_MISALIGNMENT_GSENS}) {
    CalibrationOptions o;
    o.imu_model = model;
    const CalibrationResult r = calibrate(d, VIC_BACKEND_BATCH_ML, o);
    EXPECT_TRUE(r.converged);
    const Eigen::Matrix4d T_cam_imu = r.cameras[0].T_cam_imu;
    const Eigen::Vector3d p = -T_cam_imu.topLeftCorner<3, 3>().transpose() * T_cam_imu.topRightCorner<3, 1>();
    // The references differ by ~7 mm; ours must lie within 10 mm of each, and its rotation within
    // 5 mrad of EuRoC's, its time shift within 1 ms of 0 (hardware-synchronised).
    EXPECT_LT((p - p_euroc).norm(), 0.010) << imu_model_name(model);
    EXPECT_LT((p - p_basalt).norm(), 0.010) << imu_model_name(model);
    EXPECT_LT(Log(T_imu_cam.topLeftCorner<3, 3>() * T_cam_imu.topLeftCorner<3, 3>()).norm(), 5e-3);
    EXPECT_LT(std::abs(r.cameras[0].timeshift_cam_imu), 1e-3);
    EXPECT_GT(r.normalized_cost, 0.8);
    EXPECT_LT(r.normalized_cost, 1.5);
  }
}

}  // namespace
}  // namespace vic
