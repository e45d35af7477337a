// Detection on real images (shared/data/euroc-images, see its README): every tag of EuRoC's
// AprilGrid with a PnP fit (OpenCV's solvePnP, independent of vic's pose fit) through the image's
// camera at <= 0.3 px RMS, and the real checkerboard's 42 corners.
#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>
#include <string>

#include <opencv2/calib3d.hpp>

#include "detect/detect_dataset.hpp"
#include "detect/detector.hpp"
#include "models/camera.hpp"

namespace vic {
namespace {

std::string image_path(const std::string& name) {
  const char* env = std::getenv("VIC_SHARED_DATA_DIR");
  return std::string(env != nullptr ? env : VIC_SHARED_DATA_DIR) + "/euroc-images/" + name;
}

// RMS reprojection error of cv::solvePnP's pose through pinhole-radtan intrinsics.
double pnp_rms(const std::vector<Observation>& obs, const std::vector<double>& k) {
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  for (const Observation& o : obs) {
    object.emplace_back(o.p_T.x(), o.p_T.y(), o.p_T.z());
    image.emplace_back(o.uv.x(), o.uv.y());
  }
  const cv::Matx33d K(k[0], 0, k[2], 0, k[1], k[3], 0, 0, 1);
  const std::vector<double> dist{k[4], k[5], k[6], k[7]};
  cv::Mat rvec, tvec;
  EXPECT_TRUE(cv::solvePnP(object, image, K, dist, rvec, tvec, false, cv::SOLVEPNP_ITERATIVE));
  std::vector<cv::Point2d> projected;
  cv::projectPoints(object, rvec, tvec, K, dist, projected);
  double sum_sq = 0.0;
  for (size_t i = 0; i < image.size(); ++i) {
    const cv::Point2d e = projected[i] - image[i];
    sum_sq += e.dot(e);
  }
  return std::sqrt(sum_sq / image.size());
}

void expect_whole_aprilgrid(const std::string& name, const std::vector<double>& intrinsics) {
  const auto camera = std::shared_ptr<const CameraModel>(make_camera(VIC_CAMERA_PINHOLE_RADTAN, intrinsics, 752, 480));
  const Target target = Target::aprilgrid(6, 6, 0.088, 0.3, 2);
  const Detection d = make_target_detector(target, camera)->detect(read_gray_image(image_path(name)));
  ASSERT_EQ(d.outcome, DetectionOutcome::kAccepted);
  EXPECT_EQ(d.observations.size(), 144u);  // all 36 tags
  const double rms = pnp_rms(d.observations, intrinsics);
  std::cout << name << ": " << d.observations.size() << " corners, solvePnP RMS " << rms << " px\n";
  EXPECT_LE(rms, 0.3);
}

TEST(DetectReal, EurocCam0AprilGridRotated180) {
  const std::vector<double> cam0{458.654, 457.296, 367.215, 248.375,
                                 -0.28340811, 0.07395907, 0.00019359, 1.76187114e-05};
  expect_whole_aprilgrid("cam0_april_1.png", cam0);
  // The board hangs upside down: tag 0 (points 0, 1, 12, 13) at the top right of the image.
  const auto camera = std::shared_ptr<const CameraModel>(make_camera(VIC_CAMERA_PINHOLE_RADTAN, cam0, 752, 480));
  const Detection d = make_target_detector(Target::aprilgrid(6, 6, 0.088, 0.3, 2), camera)
                          ->detect(read_gray_image(image_path("cam0_april_1.png")));
  ASSERT_EQ(d.observations.size(), 144u);
  const Eigen::Vector2d p0 = d.observations.front().uv, p143 = d.observations.back().uv;
  EXPECT_GT(p0.x(), p143.x() + 200);
  EXPECT_LT(p0.y(), p143.y() - 200);
}

TEST(DetectReal, EurocCam1AprilGrid) {
  expect_whole_aprilgrid("cam1_1403709395937837056.png",
                         {457.587, 456.134, 379.999, 255.238, -0.28368365, 0.07451284, -0.00010473, -3.555e-05});
}

TEST(DetectReal, Checkerboard7x6) {
  // The camera is unknown: a plausible pinhole, and no residual pruning (the test is the finding).
  const auto camera = std::shared_ptr<const CameraModel>(make_camera(VIC_CAMERA_PINHOLE, {500, 500, 319.5, 239.5}, 640, 480));
  DetectOptions options;
  options.max_residual_px = options.max_rms_px = options.min_outlier_px = 1e3;
  const Target target = Target::checkerboard(6, 7, 0.028, 0.028);
  const cv::Mat gray = read_gray_image(image_path("chessboard_7x6.jpg"));
  const Detection d = make_target_detector(target, camera, options)->detect(gray);
  ASSERT_EQ(d.outcome, DetectionOutcome::kAccepted);
  ASSERT_EQ(d.observations.size(), 42u);
  // A grid in id order: along a row the next corner is about one square away in the same
  // direction, and the square bounded by ids 0, 1, 7 and 8 is a dark one.
  const Eigen::Vector2d step = d.observations[1].uv - d.observations[0].uv;
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c + 1 < 7; ++c) {
      const Eigen::Vector2d s = d.observations[r * 7 + c + 1].uv - d.observations[r * 7 + c].uv;
      EXPECT_GT(s.dot(step), 0.6 * step.squaredNorm()) << r << "," << c;
    }
  }
  auto centre_grey = [&](int id) {
    const Eigen::Vector2d m = 0.25 * (d.observations[id].uv + d.observations[id + 1].uv +
                                      d.observations[id + 7].uv + d.observations[id + 8].uv);
    return gray.at<uint8_t>(static_cast<int>(m.y()), static_cast<int>(m.x()));
  };
  EXPECT_LT(centre_grey(0) + 60, centre_grey(1));
}

}  // namespace
}  // namespace vic
