// The batch-ml extensions for the diagnosis (issue 6): the finer parameter groups, the rolling
// shutter and camera-intrinsics error term (finite differences), line delay and focal length
// recovered from simulated data, score tests of held-fixed groups, the robust loss against outliers,
// the IMU noise scales, the cost parts and the residual details.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <set>
#include <string>

#include "common/error.hpp"
#include "estimate/batch_factors.hpp"
#include "estimate/calibrate.hpp"
#include "jacobian_check.hpp"
#include "math/so3.hpp"
#include "models/camera.hpp"
#include "mpu9150_setup.hpp"
#include "sim/simulator.hpp"

namespace vic {
namespace {

// Upper 0.1 % points of chi-square (p = 1e-3) by degrees of freedom.
double chi2_999(int dof) {
  switch (dof) {
    case 1: return 10.828;
    case 2: return 13.816;
    case 3: return 16.266;
    case 6: return 22.458;
    case 8: return 26.124;
    case 9: return 27.877;
  }
  return 1e300;
}

const ScoreTest* find_test(const CalibrationResult& r, const std::string& name) {
  for (const ScoreTest& t : r.score_tests) {
    if (t.name == name) return &t;
  }
  return nullptr;
}

int param_index(const CalibrationResult& r, const std::string& name) {
  for (size_t i = 0; i < r.parameter_names.size(); ++i) {
    if (r.parameter_names[i] == name) return static_cast<int>(i);
  }
  return -1;
}

// Nikolic 2016 Table II (MPU9150) noise, 400 Hz IMU, 20 Hz camera, a 3 ms shift, an ideal IMU.
SimConfig sim_config(uint64_t seed, double duration_s) {
  return test::mpu9150_config(seed, duration_s, /*imu_intrinsics=*/false);
}

// Extrinsic error (rotation d with R = R_true Exp(d), p_imu_cam) of a result.
Eigen::Matrix<double, 6, 1> extrinsic_error(const CalibrationResult& r, const CalibrationResult& truth) {
  const Eigen::Matrix4d& T = r.cameras[0].T_cam_imu;
  const Eigen::Matrix4d& Tt = truth.cameras[0].T_cam_imu;
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = Log(Tt.topLeftCorner<3, 3>().transpose() * T.topLeftCorner<3, 3>());
  e.tail<3>() = -T.topLeftCorner<3, 3>().transpose() * T.topRightCorner<3, 1>() +
                Tt.topLeftCorner<3, 3>().transpose() * Tt.topRightCorner<3, 1>();
  return e;
}

// ------------------------------------------------------------------------------------------------
// Parameter groups.

TEST(BatchGroups, NamesAreUniqueAndRoundTrip) {
  std::set<std::string> names;
  for (int g = 0; g < kNumParamGroups; ++g) {
    const ParamGroup group = static_cast<ParamGroup>(g);
    const std::string name = param_group_name(group);
    EXPECT_TRUE(names.insert(name).second) << name;
    ParamGroup back;
    ASSERT_TRUE(param_group_from_name(name.c_str(), &back));
    EXPECT_EQ(back, group);
    if (g + 1 < kNumParamGroups) EXPECT_EQ(kParamGroupOffset[g] + kParamGroupDim[g], kParamGroupOffset[g + 1]);
  }
  ParamGroup unused;
  EXPECT_FALSE(param_group_from_name("gyro_scale_misalignment", &unused));
  EXPECT_EQ(ParamLayout(8).full_dim(), kFixedParamDim + 8);
  EXPECT_EQ(ParamLayout(8).group_of(kFixedParamDim + 7), ParamGroup::kCameraIntrinsics);
  EXPECT_EQ(ParamLayout(8).group_of(param_group_offset(ParamGroup::kLineDelay)), ParamGroup::kLineDelay);
}

TEST(BatchGroups, ScaleAndMisalignmentCoverTheMatricesOnce) {
  // S_g: its 6 lower-triangle entries; S_a: all 9 entries; each exactly once.
  int count_g[3][3] = {}, count_a[3][3] = {};
  for (ParamGroup g : {ParamGroup::kGyroScale, ParamGroup::kGyroMisalignment}) {
    for (int i = 0; i < kParamGroupDim[static_cast<int>(g)]; ++i) {
      int r, c;
      imu_group_entry(g, i, &r, &c);
      ++count_g[r][c];
      EXPECT_EQ(r == c, g == ParamGroup::kGyroScale);
    }
  }
  for (ParamGroup g : {ParamGroup::kAccelScale, ParamGroup::kAccelMisalignment}) {
    for (int i = 0; i < kParamGroupDim[static_cast<int>(g)]; ++i) {
      int r, c;
      imu_group_entry(g, i, &r, &c);
      ++count_a[r][c];
      EXPECT_EQ(r == c, g == ParamGroup::kAccelScale);
    }
  }
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(count_g[r][c], c <= r ? 1 : 0);
      EXPECT_EQ(count_a[r][c], 1);
    }
  }
  // The presets: the same parameters as the former S_g (6), S_a (9) and T_g (9) groups.
  auto dim_of = [](unsigned bits) {
    int n = 0;
    for (int g = 0; g < kNumParamGroups; ++g) {
      if (bits & param_group_bit(static_cast<ParamGroup>(g))) n += kParamGroupDim[g];
    }
    return n;
  };
  EXPECT_EQ(imu_model_groups(VIC_IMU_CALIBRATED), 0u);
  EXPECT_EQ(dim_of(imu_model_groups(VIC_IMU_SCALE_MISALIGNMENT)), 15);
  EXPECT_EQ(dim_of(imu_model_groups(VIC_IMU_SCALE_MISALIGNMENT_GSENS)), 24);

  // A step on each group moves its entries.
  BatchParameters p;
  p.camera_params = Eigen::VectorXd::Constant(2, 1.0);
  VectorFullParams d = VectorFullParams::LinSpaced(kFixedParamDim + 2, 1.0, kFixedParamDim + 2.0);
  apply_parameter_step(d, &p);
  EXPECT_EQ(p.imu.S_g(1, 1), 1.0 + d(param_group_offset(ParamGroup::kGyroScale) + 1));
  EXPECT_EQ(p.imu.S_g(2, 1), d(param_group_offset(ParamGroup::kGyroMisalignment) + 2));
  EXPECT_EQ(p.imu.S_g(0, 1), 0.0);
  EXPECT_EQ(p.imu.S_a(1, 2), d(param_group_offset(ParamGroup::kAccelMisalignment) + 3));
  EXPECT_EQ(p.line_delay, d(param_group_offset(ParamGroup::kLineDelay)));
  EXPECT_EQ(p.camera_params(1), 1.0 + d(kFixedParamDim + 1));
  EXPECT_EQ(parameter_group_value(p, ParamGroup::kAccelMisalignment)(3), p.imu.S_a(1, 2));
}

TEST(BatchGroups, PresetEqualsItsGroupsAsExtraGroups) {
  const SimOutput sim = simulate(sim_config(21, 5.0));
  CalibrationOptions preset;
  preset.imu_model = VIC_IMU_SCALE_MISALIGNMENT;
  CalibrationOptions extra;
  extra.extra_groups = imu_model_groups(VIC_IMU_SCALE_MISALIGNMENT);
  const CalibrationResult a = calibrate(sim.dataset, VIC_BACKEND_BATCH_ML, preset);
  const CalibrationResult b = calibrate(sim.dataset, VIC_BACKEND_BATCH_ML, extra);
  EXPECT_EQ(a.cameras[0].T_cam_imu, b.cameras[0].T_cam_imu);
  EXPECT_EQ(a.imu.S_g, b.imu.S_g);
  EXPECT_EQ(a.imu.S_a, b.imu.S_a);
  EXPECT_EQ(a.parameter_covariance, b.parameter_covariance);
}

// ------------------------------------------------------------------------------------------------
// The rolling-shutter / intrinsics error term.

std::unique_ptr<CameraModel> euroc_camera() {
  return make_camera(VIC_CAMERA_PINHOLE_RADTAN,
                     {458.654, 457.296, 367.215, 248.375, -0.28340811, 0.07395907, 0.00019359, 1.76187114e-05}, 752, 480);
}

struct RollingInput {
  NavState x;
  Eigen::Matrix3d R_C_B;
  Eigen::Vector3d p_B_C;
  double line_delay;
  Eigen::VectorXd camera_params;
};

TEST(BatchFactors, RollingShutterJacobiansMatchFiniteDifferences) {
  const auto camera = euroc_camera();
  RollingInput in;
  in.x.R_T_B = Exp(Eigen::Vector3d(3.0, 0.2, -0.1));
  in.x.p_T_B = Eigen::Vector3d(0.3, 0.25, 0.9);
  in.x.v_T_B = Eigen::Vector3d(0.4, -0.3, 0.2);
  in.R_C_B = Exp(Eigen::Vector3d(0.05, -0.03, 1.55));
  in.p_B_C = Eigen::Vector3d(-0.02, -0.065, 0.01);
  in.line_delay = 3e-5;
  in.camera_params = camera->params();
  const Eigen::Vector3d w_B(0.8, -1.2, 0.5);
  // A point low in the image (row ~400: 160 rows after the middle, 4.8 ms).
  const Eigen::Vector3d p_C_wanted(0.12, 0.3, 0.95);
  const Eigen::Vector3d p_T = in.x.R_T_B * (in.R_C_B.transpose() * p_C_wanted + in.p_B_C) + in.x.p_T_B;
  Eigen::Vector2d uv;
  ASSERT_TRUE(camera->project(p_C_wanted, &uv));
  ASSERT_GT(uv.y(), 380.0);
  uv += Eigen::Vector2d(0.7, -0.4);

  Eigen::Vector2d e;
  VisualJacobians J;
  ASSERT_TRUE(visual_residual_rolling(*camera, in.x, w_B, in.R_C_B, in.p_B_C, in.line_delay, p_T, uv, &e, &J, true));
  // The rolling shutter moves the corner by pixels at this rate.
  EXPECT_GT((e - Eigen::Vector2d(-0.7, 0.4)).norm(), 1.0);
  const int n = camera->num_params();
  Eigen::MatrixXd Ja(2, 16 + n);
  Ja << J.state, J.extrinsic, J.line_delay, J.camera;
  auto plus = [](const RollingInput& a, const Eigen::VectorXd& d) {
    RollingInput o = a;
    Vector15d dx = Vector15d::Zero();
    dx.head<9>() = d.head<9>();
    apply_state_step(dx, &o.x);
    o.R_C_B = a.R_C_B * Exp(Eigen::Vector3d(d.segment<3>(9)));
    o.p_B_C += d.segment<3>(12);
    o.line_delay += d(15);
    o.camera_params += d.tail(a.camera_params.size());
    return o;
  };
  auto f = [&](const RollingInput& a) -> Eigen::Vector2d {
    std::unique_ptr<CameraModel> c = camera->clone();
    c->set_params(a.camera_params);
    Eigen::Vector2d r;
    EXPECT_TRUE(visual_residual_rolling(*c, a.x, w_B, a.R_C_B, a.p_B_C, a.line_delay, p_T, uv, &r, nullptr, false));
    return r;
  };
  test::JacobianCheckOptions opt;
  opt.manifold_step = 1e-6;
  opt.abs_floor = 1e-2;
  test::expect_jacobian_near_manifold(f, in, plus, Ja, 1e-5, opt);
}

TEST(BatchFactors, RollingShutterWithoutLineDelayIsTheGlobalShutterTerm) {
  const auto camera = euroc_camera();
  NavState x;
  x.R_T_B = Exp(Eigen::Vector3d(3.0, 0.2, -0.1));
  x.p_T_B = Eigen::Vector3d(0.3, 0.25, 0.9);
  x.v_T_B = Eigen::Vector3d(0.4, -0.3, 0.2);
  const Eigen::Matrix3d R_C_B = Exp(Eigen::Vector3d(0.05, -0.03, 1.55));
  const Eigen::Vector3d p_B_C(-0.02, -0.065, 0.01);
  const Eigen::Vector3d p_T = x.R_T_B * (R_C_B.transpose() * Eigen::Vector3d(0.1, -0.1, 1.0) + p_B_C) + x.p_T_B;
  const Eigen::Vector2d uv(400.0, 150.0);
  Eigen::Vector2d e1, e2;
  Eigen::Matrix<double, 2, 6> J_state, J_extrinsic;
  VisualJacobians J;
  ASSERT_TRUE(visual_residual(*camera, x, R_C_B, p_B_C, p_T, uv, &e1, &J_state, &J_extrinsic));
  ASSERT_TRUE(visual_residual_rolling(*camera, x, Eigen::Vector3d(1, 2, 3), R_C_B, p_B_C, 0.0, p_T, uv, &e2, &J, false));
  EXPECT_LT((e1 - e2).norm(), 1e-12);
  EXPECT_LT((J.state.leftCols<6>() - J_state).norm(), 1e-9 * J_state.norm());
  EXPECT_EQ(J.state.rightCols<3>().norm(), 0.0);
  EXPECT_LT((J.extrinsic - J_extrinsic).norm(), 1e-9 * J_extrinsic.norm());
}

// ------------------------------------------------------------------------------------------------
// End to end on simulated data.

TEST(BatchExtensions, LineDelayIsRecoveredAndItsScoreTestFires) {
  SimConfig c = sim_config(22, 8.0);
  c.line_delay = 30e-6;
  const SimOutput sim = simulate(c);
  // Fitted without a line delay: the score test of line_delay is far beyond chance.
  CalibrationOptions base;
  base.score_tests = true;
  const CalibrationResult r0 = calibrate(sim.dataset, VIC_BACKEND_BATCH_ML, base);
  const ScoreTest* t = find_test(r0, "line_delay");
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->dof, 1);
  EXPECT_GT(t->statistic, chi2_999(1));
  // Its one-step estimate lands near the truth.
  EXPECT_NEAR(t->estimate(0), 30e-6, 10e-6);
  // Estimated: within 3 sigma of the truth.
  CalibrationOptions o;
  o.extra_groups = param_group_bit(ParamGroup::kLineDelay);
  const CalibrationResult r = calibrate(sim.dataset, VIC_BACKEND_BATCH_ML, o);
  ASSERT_TRUE(r.cameras[0].line_delay.has_value());
  const double sigma = r.cameras[0].sigma_line_delay;
  EXPECT_GT(sigma, 0.0);
  EXPECT_LT(sigma, 3e-6);
  EXPECT_LT(std::abs(*r.cameras[0].line_delay - 30e-6), 3.0 * sigma) << *r.cameras[0].line_delay << " +- " << sigma;
  EXPECT_EQ(param_index(r, "line_delay[0]"), static_cast<int>(r.parameter_names.size()) - 1);
  EXPECT_TRUE(r.observability[static_cast<int>(ParamGroup::kLineDelay)].estimated);
  EXPECT_LT(r.normalized_cost, r0.normalized_cost);
}

TEST(BatchExtensions, FocalErrorIsRecoveredWithTheIntrinsicsFree) {
  SimConfig c = sim_config(23, 8.0);
  c.camchain_error.focal_scale = 1.007;
  const SimOutput sim = simulate(c);
  CalibrationOptions base;
  base.score_tests = true;
  const CalibrationResult r0 = calibrate(sim.dataset, VIC_BACKEND_BATCH_ML, base);
  const ScoreTest* t = find_test(r0, "camera_intrinsics");
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->dof, 8);
  EXPECT_GT(t->statistic, chi2_999(8));

  CalibrationOptions o;
  o.extra_groups = param_group_bit(ParamGroup::kCameraIntrinsics);
  const CalibrationResult r = calibrate(sim.dataset, VIC_BACKEND_BATCH_ML, o);
  const Eigen::VectorXd& est = r.cameras[0].camera->params();
  const Eigen::VectorXd& truth = sim.truth.cameras[0].camera->params();
  const Eigen::VectorXd& sigma = r.cameras[0].sigma_camera_params;
  ASSERT_EQ(sigma.size(), 8);
  // The written focal lengths are 0.7 % (3.2 px) off; the estimate is back within 3 sigma.
  EXPECT_GT(std::abs(sim.dataset.cameras[0].model->params()(0) - truth(0)), 3.0);
  for (int i = 0; i < 2; ++i) {
    EXPECT_GT(sigma(i), 0.0);
    EXPECT_LT(std::abs(est(i) - truth(i)), 3.0 * sigma(i)) << "focal " << i << ": " << est(i) << " vs " << truth(i);
  }
  // And the extrinsics with them.
  const Eigen::Matrix<double, 6, 1> e = extrinsic_error(r, sim.truth);
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(std::abs(e(i)), 3.0 * r.cameras[0].sigma_rotation_rad(i)) << i;
    EXPECT_LT(std::abs(e(3 + i)), 3.0 * r.cameras[0].sigma_translation_m(i)) << i;
  }
}

TEST(BatchExtensions, ScoreTestsOfAbsentGroupsLookChiSquare) {
  // Data without any of the held-fixed effects: each statistic is chi-square(dof); over the groups
  // and seeds the sum has mean sum(dof) (the groups' statistics are correlated, so the spread is
  // wider than for independent ones: the bounds allow for a factor 2 in the variance).
  double sum = 0.0;
  int dof = 0;
  for (uint64_t seed = 31; seed < 34; ++seed) {
    CalibrationOptions o;
    o.score_tests = true;
    const CalibrationResult r = calibrate(simulate(sim_config(seed, 6.0)).dataset, VIC_BACKEND_BATCH_ML, o);
    ASSERT_EQ(r.score_tests.size(), 7u);  // gyro_scale .. accel_misalignment, line_delay, camera_intrinsics
    for (const ScoreTest& t : r.score_tests) {
      EXPECT_LT(t.statistic, chi2_999(t.dof)) << t.name << " seed " << seed;
      sum += t.statistic;
      dof += t.dof;
    }
  }
  const double sd = std::sqrt(2.0 * 2.0 * dof);
  EXPECT_GT(sum, dof - 3.0 * sd);
  EXPECT_LT(sum, dof + 3.0 * sd);
}

TEST(BatchExtensions, HuberLossRestoresTheOutlierFreeAccuracy) {
  // 3 % of the corners 10-20 px off; the camera-only pre-filter off, so that only the loss guards.
  SimConfig c = sim_config(24, 8.0);
  const SimOutput clean = simulate(c);
  c.outlier_fraction = 0.03;
  const SimOutput dirty = simulate(c);
  CalibrationOptions o;
  o.pixel_sigma_px = c.pixel_noise_px;
  o.outlier_rejection_sigmas = 0.0;
  const CalibrationResult r_clean = calibrate(clean.dataset, VIC_BACKEND_BATCH_ML, o);
  const CalibrationResult r_plain = calibrate(dirty.dataset, VIC_BACKEND_BATCH_ML, o);
  o.robust_loss = CalibrationOptions::RobustLoss::kHuber;
  o.robust_threshold_sigmas = 3.0;
  const CalibrationResult r_huber = calibrate(dirty.dataset, VIC_BACKEND_BATCH_ML, o);
  const Eigen::Matrix<double, 6, 1> e_clean = extrinsic_error(r_clean, clean.truth);
  const Eigen::Matrix<double, 6, 1> e_plain = extrinsic_error(r_plain, dirty.truth);
  const Eigen::Matrix<double, 6, 1> e_huber = extrinsic_error(r_huber, dirty.truth);
  // Normalised by the clean fit's sigmas.
  Eigen::Matrix<double, 6, 1> s;
  s << r_clean.cameras[0].sigma_rotation_rad, r_clean.cameras[0].sigma_translation_m;
  const double z_plain = e_plain.cwiseQuotient(s).norm(), z_huber = e_huber.cwiseQuotient(s).norm();
  const double z_clean = e_clean.cwiseQuotient(s).norm();
  EXPECT_GT(z_plain, 2.0 * z_huber) << z_plain << " " << z_huber << " " << z_clean;
  // Huber with 3 % outliers is within 1 sigma (norm over the 6 components) of the clean estimate.
  EXPECT_LT((e_huber - e_clean).cwiseQuotient(s).norm(), 1.0) << z_huber << " " << z_clean;
  EXPECT_GT(r_huber.cost_parts.visual, r_huber.cost_parts.visual_robust);
}

TEST(BatchExtensions, CostPartsDetailsAndNoiseScales) {
  const SimOutput sim = simulate(sim_config(25, 5.0));
  CalibrationOptions o;
  o.keep_residual_details = true;
  const CalibrationResult r = calibrate(sim.dataset, VIC_BACKEND_BATCH_ML, o);
  const CostParts& p = r.cost_parts;
  ASSERT_TRUE(r.details.has_value());
  const ResidualDetails& d = *r.details;
  const int K = r.frames_used;
  EXPECT_EQ(static_cast<int>(d.frames.size()), K);
  EXPECT_EQ(static_cast<int>(d.imu_intervals.size()), K - 1);
  EXPECT_EQ(p.gyro_white_rows, 3 * (K - 1));
  EXPECT_EQ(p.accel_white_rows, 6 * (K - 1));
  EXPECT_EQ(p.gyro_bias_walk_rows, 3 * (K - 1));
  EXPECT_EQ(2 * static_cast<int>(d.corners.size()), p.visual_rows);
  // The parts add up to the cost (the frame states absorb most of the inertial rows' freedom, so
  // the inertial parts lie far below their row counts).
  EXPECT_GT(p.gyro_white, 0.0);
  EXPECT_LT(p.gyro_white, p.gyro_white_rows);
  const double dof = p.visual_rows + 15.0 * (K - 1) - 15.0 * K - static_cast<double>(r.parameter_names.size());
  EXPECT_NEAR((p.visual + p.gyro_white + p.accel_white + p.gyro_bias_walk + p.accel_bias_walk) / dof,
              r.normalized_cost, 1e-9);
  // The details at the final estimate: their squares add up to the parts (to the last tiny step).
  double sq = 0.0;
  for (const CornerResidual& c : d.corners) sq += c.du * c.du + c.dv * c.dv;
  EXPECT_NEAR(sq / p.visual, 1.0, 1e-3);
  double sq_g = 0.0;
  for (const ImuIntervalResidual& i : d.imu_intervals) sq_g += i.gyro_white.squaredNorm();
  EXPECT_NEAR(sq_g / p.gyro_white, 1.0, 1e-3);
  // States in W: gravity-aligned, the biases those of the estimate.
  const FrameStateEstimate& f = d.frames[K / 2];
  EXPECT_NEAR(f.R_W_B.determinant(), 1.0, 1e-12);
  EXPECT_LT((d.R_W_T * r.gravity_target - Eigen::Vector3d(0, 0, -9.81)).norm(), 1e-9);
  EXPECT_EQ(f.t_ns, d.imu_intervals[K / 2].t_start_ns);
  EXPECT_LT((f.b_g - sim.truth.gyro_bias).norm(), 1e-3);

  o.bias_walk_scale = -1.0;
  EXPECT_THROW(calibrate(sim.dataset, VIC_BACKEND_BATCH_ML, o), Error);
}

TEST(BatchExtensions, NoiseScalesMatchAnUnderstatedImuNoise) {
  // The IMU's noise (white and random walk) is 3 x what imu.yaml states: with the scales the fit's
  // normalised cost is back at 1, without them it is higher. (Only slightly: the frame states, 15
  // per frame against 15 inertial rows per interval, absorb most of the inertial residual, so the
  // cost responds to the IMU noise mainly through the visual rows.)
  SimConfig c = sim_config(26, 6.0);
  c.imu_noise_scale = 3.0;
  const SimOutput sim = simulate(c);
  CalibrationOptions o;
  const CalibrationResult stated = calibrate(sim.dataset, VIC_BACKEND_BATCH_ML, o);
  o.imu_noise_scale = 3.0;
  o.bias_walk_scale = 3.0;
  const CalibrationResult scaled = calibrate(sim.dataset, VIC_BACKEND_BATCH_ML, o);
  EXPECT_NEAR(scaled.normalized_cost, 1.0, 0.03);
  EXPECT_GT(stated.normalized_cost, scaled.normalized_cost + 0.01);
  // A stiffer IMU model leaves less of the motion to the inertial residuals.
  EXPECT_LT(stated.cost_parts.gyro_white, scaled.cost_parts.gyro_white);
}

}  // namespace
}  // namespace vic
