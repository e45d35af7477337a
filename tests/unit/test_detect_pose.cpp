// The planar pose fit of the detection's consistency check (lib/detect/pose_fit.hpp) against
// synthetic correspondences with a known pose.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "detect/pose_fit.hpp"
#include "math/so3.hpp"
#include "models/camera.hpp"

namespace vic {
namespace {

struct Case {
  std::vector<Eigen::Vector3d> p_T;
  std::vector<Eigen::Vector2d> uv;
};

Case make_case(const CameraModel& camera, const Eigen::Matrix3d& R, const Eigen::Vector3d& t, double noise,
               uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> N(0.0, noise);
  Case c;
  for (int i = 0; i < 8; ++i) {
    for (int j = 0; j < 6; ++j) {
      const Eigen::Vector3d p(0.04 * i, 0.04 * j, 0.0);
      Eigen::Vector2d uv;
      EXPECT_TRUE(camera.project(R * p + t, &uv));
      c.p_T.push_back(p);
      c.uv.push_back(uv + Eigen::Vector2d(N(rng), N(rng)));
    }
  }
  return c;
}

TEST(PlanePose, RecoversTheExactPoseThroughAFisheye) {
  const auto camera = make_camera(VIC_CAMERA_DS, {-0.2, 0.6, 160.0, 160.0, 255.5, 255.5}, 512, 512);
  const Eigen::Matrix3d R = Exp(Eigen::Vector3d(0.5, -0.3, 2.0));
  const Eigen::Vector3d t(-0.1, 0.05, 0.6);
  const Case c = make_case(*camera, R, t, 0.0, 1);
  PlanePose pose;
  std::vector<double> residual;
  ASSERT_TRUE(fit_plane_pose(*camera, c.p_T, c.uv, 1.0, false, &pose, &residual));
  EXPECT_LT(Log(pose.R_cam_target.transpose() * R).norm(), 1e-9);
  EXPECT_LT((pose.t_cam_target - t).norm(), 1e-9);
  for (double r : residual) EXPECT_LT(r, 1e-7);
}

TEST(PlanePose, NoiseGivesResidualsOfTheNoise) {
  const auto camera = make_camera(VIC_CAMERA_PINHOLE_RADTAN,
                                  {458.654, 457.296, 367.215, 248.375, -0.2834, 0.0740, 0.0002, 0.00002}, 752, 480);
  const Eigen::Matrix3d R = Exp(Eigen::Vector3d(2.9, 0.2, 0.1));
  const Case c = make_case(*camera, R, Eigen::Vector3d(0.1, 0.1, 0.8), 0.2, 2);
  PlanePose pose;
  std::vector<double> residual;
  ASSERT_TRUE(fit_plane_pose(*camera, c.p_T, c.uv, 1.0, false, &pose, &residual));
  double sum_sq = 0.0;
  for (double r : residual) sum_sq += r * r;
  // 48 points, 6 parameters: E[sum r^2] = (2 * 48 - 6) 0.2^2.
  EXPECT_NEAR(sum_sq / ((2 * 48 - 6) * 0.04), 1.0, 0.35);
}

// The Huber loss keeps a gross outlier from dragging the pose: it alone has a large residual.
TEST(PlanePose, OutlierStandsOut) {
  const auto camera = make_camera(VIC_CAMERA_PINHOLE, {400, 400, 320, 240}, 640, 480);
  const Eigen::Matrix3d R = Exp(Eigen::Vector3d(0.2, 0.1, 0.3));
  Case c = make_case(*camera, R, Eigen::Vector3d(-0.1, -0.1, 0.7), 0.05, 3);
  c.uv[17] += Eigen::Vector2d(25.0, -10.0);
  PlanePose pose;
  std::vector<double> residual;
  ASSERT_TRUE(fit_plane_pose(*camera, c.p_T, c.uv, 1.0, false, &pose, &residual));
  for (size_t i = 0; i < residual.size(); ++i) {
    if (i == 17) {
      EXPECT_GT(residual[i], 20.0);
    } else {
      EXPECT_LT(residual[i], 0.5) << i;
    }
  }
}

// A rolling shutter: each point seen at the pose of its own row (constant velocity during readout).
// The 12-parameter fit explains the points (to the prior's pull, far below any noise) and finds the
// rotation rate; the global-shutter fit cannot explain them. (The rates are partly confounded with
// the pose for a planar target seen over part of the rows, where the prior settles them: only the
// rotation rate is checked, loosely.)
TEST(PlanePose, RollingShutterVelocitiesAreRecovered) {
  const auto camera = make_camera(VIC_CAMERA_PINHOLE_RADTAN,
                                  {458.654, 457.296, 367.215, 248.375, -0.2834, 0.0740, 0.0002, 0.00002}, 752, 480);
  PlanePose truth;
  truth.R_cam_target = Exp(Eigen::Vector3d(2.9, 0.2, 0.1));
  truth.t_cam_target = Eigen::Vector3d(0.1, 0.1, 0.8);
  truth.w_per_row = Eigen::Vector3d(1e-4, -6e-5, 3e-5);  // ~2 rad/s at 30 us per row
  truth.u_per_row = Eigen::Vector3d(2e-5, 1e-5, -1e-5);
  truth.row0 = 240.0;
  std::vector<Eigen::Vector3d> p_T;
  std::vector<Eigen::Vector2d> uv;
  for (int i = 0; i < 8; ++i) {
    for (int j = 0; j < 6; ++j) {
      const Eigen::Vector3d p(0.04 * i, 0.04 * j, 0.0);
      Eigen::Vector2d q;
      ASSERT_TRUE(truth.project(*camera, p, &q));
      // The projection's row must be the row the pose was taken at (the fixed point).
      Eigen::Vector2d check;
      ASSERT_TRUE(camera->project(truth.point_in_camera(p, q.y()), &check));
      ASSERT_LT((check - q).norm(), 1e-6);
      p_T.push_back(p);
      uv.push_back(q);
    }
  }
  PlanePose pose;
  std::vector<double> residual;
  ASSERT_TRUE(fit_plane_pose(*camera, p_T, uv, 1.0, true, &pose, &residual));
  const double rolling = *std::max_element(residual.begin(), residual.end());
  EXPECT_LT(rolling, 0.02);
  EXPECT_LT((pose.w_per_row - truth.w_per_row).norm(), 0.25 * truth.w_per_row.norm());
  ASSERT_TRUE(fit_plane_pose(*camera, p_T, uv, 1.0, false, &pose, &residual));
  EXPECT_GT(*std::max_element(residual.begin(), residual.end()), 20.0 * rolling);
}

TEST(PlanePose, TooFewOrDegeneratePointsFail) {
  const auto camera = make_camera(VIC_CAMERA_PINHOLE, {400, 400, 320, 240}, 640, 480);
  PlanePose pose;
  std::vector<double> residual;
  const std::vector<Eigen::Vector3d> three(3, Eigen::Vector3d::Zero());
  EXPECT_FALSE(fit_plane_pose(*camera, three, std::vector<Eigen::Vector2d>(3, Eigen::Vector2d(1, 1)), 1.0,
                              false, &pose, &residual));
  const std::vector<Eigen::Vector3d> same(6, Eigen::Vector3d(0.1, 0.1, 0.0));
  EXPECT_FALSE(fit_plane_pose(*camera, same, std::vector<Eigen::Vector2d>(6, Eigen::Vector2d(300, 200)), 1.0,
                              true, &pose, &residual));
}

}  // namespace
}  // namespace vic
