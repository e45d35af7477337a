// The simulator's corners: the true projection at the exposure time on the IMU clock (time-shift
// sign, rolling-shutter row time), realistic detections (whole tags, inside the image), the written
// camchain's error, other camera models and targets. The reference projections are computed here
// from the ground-truth CSV states, truth T_cam_imu, T_world_target and the true camera.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <set>

#include "common/error.hpp"
#include "sim/simulator.hpp"

namespace vic {
namespace {

// Projects p_T through the truth at body pose (R_W_B, p_W_B); false if not projectable.
bool project_truth(const SimOutput& out, const Eigen::Matrix3d& R_W_B, const Eigen::Vector3d& p_W_B,
                   const Eigen::Vector3d& p_T, Eigen::Vector2d* uv) {
  const Eigen::Matrix4d& T_cam_imu = out.truth.cameras[0].T_cam_imu;
  const Eigen::Vector3d p_W = out.T_W_T.topLeftCorner<3, 3>() * p_T + out.T_W_T.topRightCorner<3, 1>();
  const Eigen::Vector3d p_B = R_W_B.transpose() * (p_W - p_W_B);
  const Eigen::Vector3d p_C = T_cam_imu.topLeftCorner<3, 3>() * p_B + T_cam_imu.topRightCorner<3, 1>();
  return out.truth.cameras[0].camera->project(p_C, uv);
}

// The ground-truth state at IMU stamp t_ns (which must be a sample's).
const GroundTruthState& state_at(const SimOutput& out, int64_t t_ns) {
  const int64_t period_ns = std::llround(1e9 / out.config.imu_rate_hz);
  const int64_t k = (t_ns - out.ground_truth.front().t_ns) / period_ns;
  EXPECT_EQ((t_ns - out.ground_truth.front().t_ns) % period_ns, 0);
  return out.ground_truth.at(k);
}

// Max |uv - projection| over a frame's corners with the body at ground-truth state `s`.
double max_error(const SimOutput& out, const Frame& frame, const GroundTruthState& s) {
  const Eigen::Matrix3d R_W_B = s.q_W_B.toRotationMatrix();
  double worst = 0.0;
  for (const Observation& o : frame.observations) {
    Eigen::Vector2d uv;
    if (!project_truth(out, R_W_B, s.p_W_B, o.p_T, &uv)) return std::numeric_limits<double>::infinity();
    worst = std::max(worst, (uv - o.uv).norm());
  }
  return worst;
}

void expect_corners_are_true_projections(const SimConfig& config) {
  const SimOutput out = simulate(config);
  const std::vector<Frame>& frames = out.dataset.cameras[0].frames;
  ASSERT_GT(frames.size(), 0.8 * sim_camera_stamps_ns(config).size());
  const int64_t shift_ns = std::llround(config.timeshift_cam_imu * 1e9);
  double worst = 0.0;
  size_t corners = 0;
  for (const Frame& frame : frames) {
    worst = std::max(worst, max_error(out, frame, state_at(out, frame.t_ns + shift_ns)));
    corners += frame.observations.size();
    for (const Observation& o : frame.observations) EXPECT_EQ(o.p_T, config.target.point(o.point_id));
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_GT(static_cast<double>(corners) / frames.size(), 40.0);
}

TEST(SimCorners, NoiseFreeCornersAreTheTrueProjectionAtTheShiftedTime) {
  SimConfig config;
  config.noise_free = true;
  config.timeshift_cam_imu = 0.01;  // two IMU periods: the exposure falls on an IMU sample
  expect_corners_are_true_projections(config);
}

TEST(SimCorners, BestFittingImuTimeIsCameraStampPlusTimeshift) {
  for (const double shift : {0.01, -0.01}) {
    SCOPED_TRACE("timeshift_cam_imu = " + std::to_string(shift));
    SimConfig config;
    config.noise_free = true;
    config.duration_s = 6.0;
    config.timeshift_cam_imu = shift;
    const SimOutput out = simulate(config);
    const std::vector<Frame>& frames = out.dataset.cameras[0].frames;
    ASSERT_GT(frames.size(), 50u);
    const int64_t period_ns = 5000000;  // 200 Hz
    for (size_t f = 0; f < frames.size(); f += 7) {
      // The camera stamp itself is an IMU stamp; search the states around it.
      int best_offset = 0;
      double best = std::numeric_limits<double>::infinity();
      for (int offset = -5; offset <= 5; ++offset) {
        const double error = max_error(out, frames[f], state_at(out, frames[f].t_ns + offset * period_ns));
        if (error < best) best = error, best_offset = offset;
      }
      EXPECT_EQ(best_offset, shift > 0 ? 2 : -2) << "frame " << f;  // t_imu = t_cam + timeshift_cam_imu
    }
  }
}

TEST(SimCorners, RollingShutterRowIsExposedAtItsRowTime) {
  SimConfig config;
  config.noise_free = true;
  config.duration_s = 5.0;
  config.timeshift_cam_imu = 0.004;
  config.line_delay = 3e-5;  // 14.4 ms readout
  const SimOutput out = simulate(config);
  const Trajectory trajectory = sim_trajectory(config);
  const double half_height = 0.5 * config.camera.height;
  double worst_row_time = 0.0, worst_mid_time = 0.0, worst_wrong_sign = 0.0;
  for (const Frame& frame : out.dataset.cameras[0].frames) {
    const double t_mid = sim_time_s(frame.t_ns) + config.timeshift_cam_imu;
    for (const Observation& o : frame.observations) {
      auto error_at = [&](double t) {
        Eigen::Matrix3d R_W_B;
        Eigen::Vector3d p_W_B;
        trajectory.pose(t, &R_W_B, &p_W_B);
        Eigen::Vector2d uv;
        EXPECT_TRUE(project_truth(out, R_W_B, p_W_B, o.p_T, &uv));
        return (uv - o.uv).norm();
      };
      // Conventions: row v is exposed at t_stamp + (v - H/2) line_delay (on the IMU clock: + timeshift).
      worst_row_time = std::max(worst_row_time, error_at(t_mid + (o.uv.y() - half_height) * config.line_delay));
      worst_mid_time = std::max(worst_mid_time, error_at(t_mid));
      worst_wrong_sign = std::max(worst_wrong_sign, error_at(t_mid - (o.uv.y() - half_height) * config.line_delay));
    }
  }
  EXPECT_LT(worst_row_time, 1e-6);
  EXPECT_GT(worst_mid_time, 0.5);
  EXPECT_GT(worst_wrong_sign, 1.0);
}

TEST(SimCorners, FramesLookLikeDetections) {
  const SimConfig config;  // noisy defaults
  const SimOutput out = simulate(config);
  const CameraStream& cam = out.dataset.cameras[0];
  ASSERT_FALSE(cam.frames.empty());
  const Target& target = out.dataset.target;
  int64_t previous = std::numeric_limits<int64_t>::min();
  for (const Frame& frame : cam.frames) {
    EXPECT_GT(frame.t_ns, previous);
    previous = frame.t_ns;
    EXPECT_GE(frame.observations.size(), static_cast<size_t>(kSimMinCornersPerFrame));
    std::set<int> ids;
    int last_id = -1;
    for (const Observation& o : frame.observations) {
      EXPECT_GT(o.point_id, last_id);  // ascending, unique
      last_id = o.point_id;
      ids.insert(o.point_id);
      EXPECT_GT(o.uv.x(), -2.0);
      EXPECT_GT(o.uv.y(), -2.0);
      EXPECT_LT(o.uv.x(), cam.model->width() + 1.5);
      EXPECT_LT(o.uv.y(), cam.model->height() + 1.5);
    }
    for (int tag = 0; tag < target.num_tags(); ++tag) {  // whole tags only
      const std::array<int, 4> c = target.tag_corner_ids(tag);
      const size_t seen = ids.count(c[0]) + ids.count(c[1]) + ids.count(c[2]) + ids.count(c[3]);
      EXPECT_TRUE(seen == 0 || seen == 4) << "tag " << tag;
    }
  }
  // The IMU starts before the first exposure and ends after the last.
  EXPECT_LT(out.dataset.imu.front().t_ns + 50000000, cam.frames.front().t_ns);
  EXPECT_GT(out.dataset.imu.back().t_ns - 50000000, cam.frames.back().t_ns);
  EXPECT_EQ(out.dataset.imu.front().t_ns, kSimEpochNs);
  // The target is in view in (almost) every frame, mostly whole.
  EXPECT_GT(cam.frames.size(), 0.95 * sim_camera_stamps_ns(config).size());
  size_t corners = 0;
  for (const Frame& frame : cam.frames) corners += frame.observations.size();
  EXPECT_GT(static_cast<double>(corners) / cam.frames.size(), 100.0);
}

TEST(SimCorners, CamchainErrorChangesOnlyTheWrittenCamera) {
  SimConfig config;
  config.duration_s = 3.0;
  const SimOutput plain = simulate(config);
  config.camchain_error.focal_scale = 1.01;
  config.camchain_error.principal_point_offset_px = Eigen::Vector2d(2.0, -1.5);
  config.camchain_error.distortion_delta = {0.01, -0.002, 0.0, 1e-4};
  const SimOutput wrong = simulate(config);
  const Eigen::VectorXd& truth = wrong.truth.cameras[0].camera->params();
  const Eigen::VectorXd& written = wrong.dataset.cameras[0].model->params();
  ASSERT_EQ(written.size(), 8);
  EXPECT_EQ(truth, plain.dataset.cameras[0].model->params());
  EXPECT_DOUBLE_EQ(written[0], 1.01 * truth[0]);
  EXPECT_DOUBLE_EQ(written[1], 1.01 * truth[1]);
  EXPECT_DOUBLE_EQ(written[2], truth[2] + 2.0);
  EXPECT_DOUBLE_EQ(written[3], truth[3] - 1.5);
  EXPECT_DOUBLE_EQ(written[4], truth[4] + 0.01);
  EXPECT_DOUBLE_EQ(written[5], truth[5] - 0.002);
  EXPECT_DOUBLE_EQ(written[6], truth[6]);
  EXPECT_DOUBLE_EQ(written[7], truth[7] + 1e-4);
  // The corners come from the true camera: identical to the run with a correct camchain.
  ASSERT_EQ(wrong.dataset.cameras[0].frames.size(), plain.dataset.cameras[0].frames.size());
  for (size_t f = 0; f < plain.dataset.cameras[0].frames.size(); ++f) {
    const Frame& a = plain.dataset.cameras[0].frames[f];
    const Frame& b = wrong.dataset.cameras[0].frames[f];
    ASSERT_EQ(a.observations.size(), b.observations.size());
    for (size_t i = 0; i < a.observations.size(); ++i) EXPECT_EQ(a.observations[i].uv, b.observations[i].uv);
  }
}

TEST(SimCorners, OtherCameraModelsProjectThroughTheTrueCamera) {
  SimConfig fisheye;  // TUM-VI-like 512x512 equidistant fisheye
  fisheye.noise_free = true;
  fisheye.duration_s = 4.0;
  fisheye.timeshift_cam_imu = -0.005;
  fisheye.camera.distortion_model = "equidistant";
  fisheye.camera.intrinsics = {190.97, 190.97, 254.93, 256.89};
  fisheye.camera.distortion_coeffs = {0.0034823894, 0.0007150348, -0.0020532361, 0.0002029367};
  fisheye.camera.width = fisheye.camera.height = 512;
  fisheye.trajectory.standoff_m = 0.6;
  expect_corners_are_true_projections(fisheye);

  SimConfig ds = fisheye;  // double sphere: xi, alpha, fu, fv, cu, cv
  ds.camera.camera_model = "ds";
  ds.camera.distortion_model = "none";
  ds.camera.intrinsics = {-0.179, 0.591, 158.28, 158.27, 254.93, 256.84};
  ds.camera.distortion_coeffs.clear();
  expect_corners_are_true_projections(ds);
}

TEST(SimCorners, CheckerboardFramesAreWhole) {
  SimConfig config;
  config.duration_s = 4.0;
  config.noise_free = true;
  config.target = Target::checkerboard(6, 7, 0.06, 0.06);  // Nikolic 2016's board
  config.trajectory.standoff_m = 0.6;
  expect_corners_are_true_projections(config);
  const SimOutput out = simulate(config);
  for (const Frame& frame : out.dataset.cameras[0].frames) EXPECT_EQ(frame.observations.size(), 42u);
}

TEST(SimCorners, ATargetNeverInViewIsAnError) {
  SimConfig config;
  config.duration_s = 2.0;
  config.camera.intrinsics = {458.654, 457.296, 3000.0, 248.375};  // the principal point far off the image
  try {
    simulate(config);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), VIC_ERROR_BAD_INPUT);
    EXPECT_NE(std::string(e.what()).find("no frame sees the target"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vic
