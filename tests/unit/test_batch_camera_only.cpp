// The camera-only consistency check before the batch solve (lib/estimate/camera_only): poses,
// the corner-noise estimate and the removal of spurious detections, against simulated truth.
#include <gtest/gtest.h>

#include <cmath>

#include "estimate/camera_only.hpp"
#include "math/so3.hpp"
#include "sim/simulator.hpp"

namespace vic {
namespace {

int total_corners(const Dataset& d) {
  int n = 0;
  for (const Frame& f : d.cameras[0].frames) n += static_cast<int>(f.observations.size());
  return n;
}

TEST(BatchCameraOnly, EstimatesTheCornerNoiseAndThePoses) {
  SimConfig c;
  c.seed = 5;
  c.duration_s = 8.0;
  c.pixel_noise_px = 0.3;
  const SimOutput sim = simulate(c);
  const Dataset& d = sim.dataset;
  const CameraOnlyFit fit = fit_camera_only(*d.cameras[0].model, d.cameras[0].frames, CameraOnlyOptions());
  // ~2 x 20000 residual coordinates: the noise estimate is good to ~0.5 % (1 sigma).
  EXPECT_NEAR(fit.sigma_px, 0.3, 0.3 * 0.02);
  EXPECT_EQ(fit.dropped_frames, 0);
  // Gaussian noise alone: beyond 5 sigma is one corner in ~270000.
  EXPECT_LE(fit.removed_corners, 2);
  // Poses against the truth: the camera pose at each exposure (IMU clock = camera stamp + shift).
  const Eigen::Matrix4d T_W_T = sim.T_W_T;
  const Trajectory traj = sim_trajectory(c);
  double worst_rot = 0.0, worst_pos = 0.0;
  for (size_t k = 0; k < d.cameras[0].frames.size(); ++k) {
    const double t = sim_time_s(d.cameras[0].frames[k].t_ns) + c.timeshift_cam_imu;
    const Eigen::Matrix4d T_T_C = T_W_T.inverse() * traj.T_W_C(t);
    worst_rot = std::max(worst_rot, Log(T_T_C.topLeftCorner<3, 3>().transpose() * fit.frames[k].R_T_C).norm());
    worst_pos = std::max(worst_pos, (T_T_C.topRightCorner<3, 1>() - fit.frames[k].p_T_C).norm());
  }
  // 0.3 px over ~100 corners at ~1 m with f ~ 460 px: ~1e-3 rad and ~1 mm per frame (1 sigma), the
  // worst of ~160 frames within ~4 sigma.
  EXPECT_LT(worst_rot, 5e-3);
  EXPECT_LT(worst_pos, 5e-3);
}

TEST(BatchCameraOnly, RemovesSpuriousDetections) {
  SimConfig c;
  c.seed = 6;
  c.duration_s = 8.0;
  c.outlier_fraction = 0.02;
  c.outlier_magnitude_px = 20.0;  // [10, 20] px from the true corner: far beyond 5 sigma of 0.3 px
  const SimOutput sim = simulate(c);
  const Dataset& d = sim.dataset;
  const CameraOnlyFit fit = fit_camera_only(*d.cameras[0].model, d.cameras[0].frames, CameraOnlyOptions());
  const double n = total_corners(d);
  const double expected = 0.02 * n;
  // Binomial spread sqrt(n p) ~ 17 for ~16000 corners; an outlier clamped to the image border may
  // land near its true corner, so allow 4 spreads below and 4 above.
  EXPECT_NEAR(fit.removed_corners, expected, 4.0 * std::sqrt(expected));
  // With the outliers gone the noise estimate is that of the inliers.
  EXPECT_NEAR(fit.sigma_px, 0.3, 0.3 * 0.03);
}

TEST(BatchCameraOnly, DropsFramesWithTooFewCorners) {
  SimConfig c;
  c.duration_s = 4.0;
  SimOutput sim = simulate(c);
  Dataset& d = sim.dataset;
  d.cameras[0].frames[3].observations.resize(5);
  CameraOnlyOptions o;
  o.min_corners = 6;
  const CameraOnlyFit fit = fit_camera_only(*d.cameras[0].model, d.cameras[0].frames, o);
  EXPECT_FALSE(fit.frames[3].valid);
  EXPECT_EQ(fit.dropped_frames, 1);
  EXPECT_EQ(fit.dropped_frame_corners, 5);
  EXPECT_TRUE(fit.frames[4].valid);
}

}  // namespace
}  // namespace vic
