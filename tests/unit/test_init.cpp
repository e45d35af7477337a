// Initialisation of batch-ml (lib/estimate/init): the time shift over +-0.2 s, the camera-IMU
// rotation from rates, and the failures that name the missing motion — against simulated truth.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "common/error.hpp"
#include "estimate/camera_only.hpp"
#include "estimate/init.hpp"
#include "math/so3.hpp"
#include "sim/simulator.hpp"

namespace vic {
namespace {

SimConfig short_config(double timeshift) {
  SimConfig c;
  c.seed = 11;
  c.duration_s = 12.0;
  c.timeshift_cam_imu = timeshift;
  return c;
}

// The camera-only poses and rotation intervals of a simulated dataset, on the integrator's clock.
struct Prepared {
  SimOutput sim;
  std::unique_ptr<ImuIntegrator> imu;
  std::vector<CameraRotationInterval> intervals;
};

Prepared prepare(const SimConfig& c) {
  Prepared p;
  p.sim = simulate(c);
  const Dataset& d = p.sim.dataset;
  const int64_t t0 = d.imu.front().t_ns;
  p.imu = std::make_unique<ImuIntegrator>(d.imu, t0, d.imu_noise);
  const CameraOnlyFit fit = fit_camera_only(*d.cameras[0].model, d.cameras[0].frames, CameraOnlyOptions());
  std::vector<double> t;
  std::vector<Eigen::Matrix3d> R;
  for (size_t k = 0; k < d.cameras[0].frames.size(); ++k) {
    if (!fit.frames[k].valid) continue;
    t.push_back(1e-9 * static_cast<double>(d.cameras[0].frames[k].t_ns - t0));
    R.push_back(fit.frames[k].R_T_C);
  }
  p.intervals = camera_rotation_intervals(t, R, 1.5 / c.camera_rate_hz);
  return p;
}

class InitTimeshift : public ::testing::TestWithParam<double> {};

TEST_P(InitTimeshift, RecoversTheShiftWithinAMillisecond) {
  const double truth = GetParam();
  const Prepared p = prepare(short_config(truth));
  const TimeshiftEstimate ts = estimate_timeshift(*p.imu, p.intervals, 0.2);
  // The grid is 0.2 ms with a parabolic refinement; the rate signals are band-limited to ~1 Hz, so
  // the correlation peak is found to well within a frame period: 1 ms is the batch's basin, not a
  // tuned figure.
  EXPECT_NEAR(ts.timeshift, truth, 1e-3);
  EXPECT_GT(ts.correlation, 0.9);
  EXPECT_GT(ts.intervals, 100);
}

INSTANTIATE_TEST_SUITE_P(Init, InitTimeshift, ::testing::Values(0.0, 0.003, 0.19, -0.19, 0.1234));

TEST(Init, RotationAndGyroBiasFromRates) {
  const Prepared p = prepare(short_config(0.004));
  const RotationEstimate rot = estimate_rotation(*p.imu, p.intervals, 0.004);
  const Eigen::Matrix3d R_true = p.sim.truth.cameras[0].T_cam_imu.topLeftCorner<3, 3>();
  // Rate noise of camera-only poses ~0.01 rad/s against ~1 rad/s of rms rate over ~230 pairs: the
  // rotation is good to ~1e-3 rad; the bias (constant part of the gyro) to ~1e-3 rad/s.
  EXPECT_LT(Log(R_true.transpose() * rot.R_C_B).norm(), 3e-3);
  EXPECT_LT((rot.b_g - p.sim.truth.gyro_bias).norm(), 3e-3);
  EXPECT_GT(rot.rate_rms_C(1), 0.1);
}

TEST(Init, NoRotationNamesTheExtrinsicRotation) {
  SimConfig c = short_config(0.0);
  c.trajectory.rotation_amplitude_rad.setZero();
  const Prepared p = prepare(c);
  try {
    estimate_rotation(*p.imu, p.intervals, 0.0);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), VIC_ERROR_NOT_OBSERVABLE);
    EXPECT_NE(std::string(e.what()).find("extrinsic_rotation"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("does not rotate"), std::string::npos) << e.what();
  }
  try {
    estimate_timeshift(*p.imu, p.intervals, 0.2);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), VIC_ERROR_NOT_OBSERVABLE);
    EXPECT_NE(std::string(e.what()).find("timeshift"), std::string::npos) << e.what();
  }
}

TEST(Init, OneAxisRotationNamesTheMissingAxis) {
  SimConfig c = short_config(0.0);
  c.trajectory.rotation_amplitude_rad = Eigen::Vector3d(0.0, 0.4, 0.0);  // pan only
  const Prepared p = prepare(c);
  try {
    estimate_rotation(*p.imu, p.intervals, 0.0);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), VIC_ERROR_NOT_OBSERVABLE);
    EXPECT_NE(std::string(e.what()).find("one axis"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vic
