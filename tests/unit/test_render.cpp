// The renderer of calibration-target images (lib/sim/render*.hpp): the printed pattern against
// libapriltag's own tag bitmaps and the conventions' geometry, and image formation (anti-aliasing,
// blur, noise, vignetting, rolling shutter, non-pinhole models) against closed-form values.
#include <gtest/gtest.h>

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>

#include <cmath>
#include <cstdlib>
#include <memory>
#include <random>
#include <vector>

#include "common/error.hpp"
#include "detect/corner_refine.hpp"
#include "math/so3.hpp"
#include "models/camera.hpp"
#include "sim/render.hpp"

namespace vic {
namespace {

std::shared_ptr<const CameraModel> pinhole(double f, double cu, double cv, int w, int h) {
  return std::shared_ptr<const CameraModel>(make_camera(VIC_CAMERA_PINHOLE, {f, f, cu, cv}, w, h));
}

Eigen::Matrix4d pose(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = R;
  T.topRightCorner<3, 1>() = t;
  return T;
}

// libapriltag's own rendering of a tag, apriltag_to_image, as a (w x h) array of 0 / 1 (white).
// (libapriltag exports no image_u8_destroy; the image is two calloc'ed blocks, freed as such.)
std::vector<uint8_t> libapriltag_bitmap(apriltag_family_t* family, int tag, int* stride) {
  image_u8_t* image = apriltag_to_image(family, tag);
  std::vector<uint8_t> bits(static_cast<size_t>(image->height * image->stride));
  for (size_t k = 0; k < bits.size(); ++k) bits[k] = image->buf[k] != 0;
  *stride = image->stride;
  std::free(image->buf);
  std::free(image);
  return bits;
}

// The tag's cells against libapriltag's apriltag_to_image (white ring, 1-cell black border, data):
// data cell d of our tag (0..5) is pixel d + 2 of that bitmap; our ring of border_bits cells is black.
void expect_tags_match_libapriltag(int border_bits) {
  const Target target = Target::aprilgrid(3, 4, 0.05, 0.3, border_bits);
  const TargetPattern pattern(target);
  std::unique_ptr<apriltag_family_t, void (*)(apriltag_family_t*)> family(tag36h11_create(),
                                                                        tag36h11_destroy);
  const int n = 6 + 2 * border_bits;
  const double S = target.tag_size, w = S / n, pitch = S * (1 + target.tag_spacing);
  for (int tag = 0; tag < target.num_tags(); ++tag) {
    int stride;
    const std::vector<uint8_t> bitmap = libapriltag_bitmap(family.get(), tag, &stride);
    const double x0 = (tag % target.cols) * pitch, y0 = (tag / target.cols) * pitch;
    for (int cy = 0; cy < n; ++cy) {
      for (int cx = 0; cx < n; ++cx) {
        const bool ring = cx < border_bits || cy < border_bits || cx >= n - border_bits ||
                          cy >= n - border_bits;
        const float expected =
            ring ? 0.0f
                 : (bitmap[(cy - border_bits + 2) * stride + cx - border_bits + 2] ? 1.0f : 0.0f);
        // Cell row 0 is the bitmap's top, toward +y.
        EXPECT_EQ(pattern.albedo(x0 + (cx + 0.5) * w, y0 + S - (cy + 0.5) * w), expected)
            << "tag " << tag << " cell " << cx << "," << cy;
      }
    }
  }
}

TEST(RenderPattern, TagBitmapsAreLibapriltagsTag36h11) {
  expect_tags_match_libapriltag(1);
  expect_tags_match_libapriltag(2);
}

// Independent statement of Kalibr's AprilGrid layout outside the tags' interiors: crossing squares
// of edge s S at every gap crossing, white gaps, white margin, nothing beyond the paper.
TEST(RenderPattern, AprilGridCrossingSquaresGapsAndPaper) {
  const Target target = Target::aprilgrid(6, 5, 0.088, 0.3, 2);
  const double S = 0.088, s = 0.3 * S, pitch = S + s, margin = 0.02;
  const TargetPattern pattern(target, margin);
  for (int i = 0; i <= target.cols; ++i) {
    for (int j = 0; j <= target.rows; ++j) {
      // Centre of crossing square (i, j), and the gaps' middles beside it.
      const double x = i * pitch - 0.5 * s, y = j * pitch - 0.5 * s;
      EXPECT_EQ(pattern.albedo(x, y), 0.0f) << i << "," << j;
      if (i < target.cols) EXPECT_EQ(pattern.albedo(x + 0.5 * pitch, y), 1.0f);
      if (j < target.rows) EXPECT_EQ(pattern.albedo(x, y + 0.5 * pitch), 1.0f);
    }
  }
  // Tag corners are X-junctions: just inside a tag's corner black, diagonally out black (the
  // crossing square), the two other quadrants white.
  const double e = 1e-4;
  const Eigen::Vector3d p = target.point(target.tag_corner_ids(7)[2]);  // upper-right of tag 7
  EXPECT_EQ(pattern.albedo(p.x() - e, p.y() - e), 0.0f);
  EXPECT_EQ(pattern.albedo(p.x() + e, p.y() + e), 0.0f);
  EXPECT_EQ(pattern.albedo(p.x() + e, p.y() - e), 1.0f);
  EXPECT_EQ(pattern.albedo(p.x() - e, p.y() + e), 1.0f);
  // The paper ends `margin` beyond the outer crossing squares.
  EXPECT_EQ(pattern.albedo(-s - margin + e, 0.01), 1.0f);
  EXPECT_EQ(pattern.albedo(-s - margin - e, 0.01), TargetPattern::kOffPaper);
  EXPECT_EQ(pattern.albedo(0.01, target.rows * pitch + margin - e), 1.0f);
  EXPECT_EQ(pattern.albedo(0.01, target.rows * pitch + margin + e), TargetPattern::kOffPaper);
}

TEST(RenderPattern, CheckerboardSquareZeroIsBlackAndColoursAlternate) {
  const Target target = Target::checkerboard(4, 5, 0.03, 0.04);
  const TargetPattern pattern(target);
  // Square bounded by corners 0, 1, cols, cols + 1 is black, its neighbours white, ...
  for (int i = 0; i <= target.rows; ++i) {
    for (int j = 0; j <= target.cols; ++j) {
      const double x = (j - 0.5) * 0.04, y = (i - 0.5) * 0.03;
      EXPECT_EQ(pattern.albedo(x, y), (i + j) % 2 == 0 ? 0.0f : 1.0f) << i << "," << j;
    }
  }
  EXPECT_EQ(pattern.albedo(0.5 * 0.04, 0.5 * 0.03), 0.0f);
}

// The conventions' AprilGrid written out independently (libapriltag's bitmaps for the codes), at
// random points: the pattern's region table must agree with it everywhere, edges included.
float reference_aprilgrid(const Target& t, double margin, double x, double y) {
  static std::unique_ptr<apriltag_family_t, void (*)(apriltag_family_t*)> family(tag36h11_create(),
                                                                               tag36h11_destroy);
  const double S = t.tag_size, s = t.tag_spacing * S, pitch = S + s;
  if (x < -s - margin || y < -s - margin || x >= t.cols * pitch + margin || y >= t.rows * pitch + margin) {
    return TargetPattern::kOffPaper;
  }
  for (int i = 0; i <= t.cols; ++i) {
    for (int j = 0; j <= t.rows; ++j) {
      if (x >= i * pitch - s && x < i * pitch && y >= j * pitch - s && y < j * pitch) return 0.0f;
    }
  }
  for (int tag = 0; tag < t.num_tags(); ++tag) {
    const double x0 = (tag % t.cols) * pitch, y0 = (tag / t.cols) * pitch;
    if (x < x0 || x >= x0 + S || y < y0 || y >= y0 + S) continue;
    const int n = 6 + 2 * t.border_bits, b = t.border_bits;
    const int cx = static_cast<int>((x - x0) / S * n), cy = static_cast<int>((y0 + S - y) / S * n);
    if (cx < b || cy < b || cx >= n - b || cy >= n - b) return 0.0f;
    int stride;
    const std::vector<uint8_t> bitmap = libapriltag_bitmap(family.get(), tag, &stride);
    return bitmap[(cy - b + 2) * stride + cx - b + 2] ? 1.0f : 0.0f;
  }
  return 1.0f;
}

TEST(RenderPattern, AprilGridAgreesWithTheLayoutEverywhere) {
  for (int border_bits : {1, 2}) {
    const Target target = Target::aprilgrid(3, 2, 0.05, 0.25, border_bits);
    const double margin = 0.01;
    const TargetPattern pattern(target, margin);
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> X(-0.03, 0.16);
    int mismatches = 0;
    for (int k = 0; k < 20000; ++k) {
      const double x = X(rng), y = X(rng);
      // Skip points within 1e-9 m of a cell boundary, where rounding may pick either side.
      const double e = 1e-9;
      const float ref = reference_aprilgrid(target, margin, x, y);
      if (ref != reference_aprilgrid(target, margin, x + e, y + e) ||
          ref != reference_aprilgrid(target, margin, x - e, y - e)) {
        continue;
      }
      mismatches += pattern.albedo(x, y) != ref;
    }
    EXPECT_EQ(mismatches, 0) << "border bits " << border_bits;
  }
}

// A frontal checkerboard seen by a pinhole camera at 10 px per square, its first column edge at
// u = 50.25: pixel 50 is three quarters the left square and one quarter the right one.
TEST(Render, AntiAliasingIsThePixelsAreaFraction) {
  const auto camera = pinhole(100.0, 50.25, 40.25, 120, 90);
  const Target target = Target::checkerboard(3, 4, 0.1, 0.1);
  RenderOptions options;
  const TargetRenderer renderer(camera, target, options);
  const cv::Mat image = renderer.render(pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 1)), 1);
  // Row 45 (y = 0.0475, square row i = 1). Square (1, 0) left of x = 0 is white, (1, 1) black.
  const double white = options.white, black = options.black;
  EXPECT_EQ(image.at<uint8_t>(45, 45), white);
  EXPECT_EQ(image.at<uint8_t>(45, 55), black);
  EXPECT_EQ(image.at<uint8_t>(45, 50), std::lround(0.75 * white + 0.25 * black));
  // Both edges cross pixel (50, 40): areas 3/4 x 3/4 and 1/4 x 1/4 black, 2 x 3/4 x 1/4 white.
  const double expected = 0.75 * 0.75 * black + 0.25 * 0.25 * black + 2 * 0.75 * 0.25 * white;
  EXPECT_EQ(image.at<uint8_t>(40, 50), std::lround(expected));
}

// Blur: the box-integrated edge convolved with a Gaussian of blur_sigma_px (squares of 20 px, so
// that the other edges are over 4 sigma away from the pixels checked).
TEST(Render, BlurIsGaussian) {
  const auto camera = pinhole(100.0, 50.25, 40.25, 120, 90);
  const Target target = Target::checkerboard(3, 4, 0.2, 0.2);
  RenderOptions options;
  options.blur_sigma_px = 1.5;
  options.supersampling = 16;
  const TargetRenderer renderer(camera, target, options);
  const cv::Mat image = renderer.render(pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 1)), 1);
  const double edge = 50.25, sigma = 1.5;
  auto Phi = [](double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); };
  for (int u = 44; u <= 56; ++u) {
    // Mean of Phi((t - edge) / sigma) over the pixel [u - 1/2, u + 1/2] (Simpson, 64 steps).
    double fraction_black = 0.0;
    const int steps = 64;
    for (int k = 0; k <= steps; ++k) {
      const double t = u - 0.5 + static_cast<double>(k) / steps;
      const double weight = (k == 0 || k == steps) ? 1 : (k % 2 ? 4 : 2);
      fraction_black += weight * Phi((t - edge) / sigma);
    }
    fraction_black /= 3.0 * steps;
    const double expected = options.white + (options.black - options.white) * fraction_black;
    EXPECT_NEAR(image.at<uint8_t>(50, u), expected, 1.0) << "u " << u;
  }
}

TEST(Render, NoiseHasItsSigmaAndIsSeeded) {
  const auto camera = pinhole(300.0, 99.5, 79.5, 200, 160);
  const Target target = Target::checkerboard(2, 2, 0.5, 0.5);  // the camera sees only white paper
  RenderOptions options;
  options.noise_sigma = 2.0;
  options.margin_m = 100.0;
  const TargetRenderer renderer(camera, target, options);
  const Eigen::Matrix4d T = pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(3.0, 3.0, 1.0));
  const cv::Mat a = renderer.render(T, 11), b = renderer.render(T, 11), c = renderer.render(T, 12);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a, c, cv::NORM_INF), 0.0);
  cv::Scalar mean, stddev;
  cv::meanStdDev(a, mean, stddev);
  EXPECT_NEAR(mean[0], options.white, 0.05);
  EXPECT_NEAR(stddev[0], 2.0, 0.05);  // 32000 samples: the std's own spread is ~0.008
}

TEST(Render, VignettingDarkensTheCorners) {
  const auto camera = pinhole(300.0, 99.5, 79.5, 200, 160);
  const Target target = Target::checkerboard(2, 2, 0.5, 0.5);
  RenderOptions options;
  options.vignetting = 0.4;
  options.margin_m = 100.0;
  const TargetRenderer renderer(camera, target, options);
  const cv::Mat image = renderer.render(pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(3, 3, 1)), 1);
  // Gain 1 - v (r / r_corner)^2: 1 at the centre, 1 - v at a corner pixel's centre.
  EXPECT_NEAR(image.at<uint8_t>(80, 100), options.white, 0.6);
  EXPECT_NEAR(image.at<uint8_t>(0, 0), options.white * 0.6, 0.6);
  EXPECT_NEAR(image.at<uint8_t>(159, 199), options.white * 0.6, 0.6);
  const double r2 = (50.0 - 99.5) * (50.0 - 99.5) / (99.5 * 99.5 + 79.5 * 79.5);
  EXPECT_NEAR(image.at<uint8_t>(80, 50), options.white * (1 - 0.4 * r2), 0.6);
}

TEST(Render, TargetBehindTheCameraIsBackground) {
  const auto camera = pinhole(100.0, 59.5, 44.5, 120, 90);
  const Target target = Target::checkerboard(3, 4, 0.1, 0.1);
  RenderOptions options;
  const TargetRenderer renderer(camera, target, options);
  const cv::Mat image = renderer.render(pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, -1)), 1);
  double lo, hi;
  cv::minMaxLoc(image, &lo, &hi);
  EXPECT_EQ(lo, options.background);
  EXPECT_EQ(hi, options.background);
}

// Texture mapping through a non-pinhole model, pixel by pixel: near every inner corner, the image
// equals a brute-force box filter of 24 x 24 sub-pixel rays, each unprojected by the model itself
// and intersected with the target plane (the renderer interpolates rays between pixel corners and
// skips the sub-samples of pixels its corners show to be uniform).
void expect_pixels_match_brute_force(std::shared_ptr<const CameraModel> camera, const Eigen::Matrix4d& T) {
  const Target target = Target::checkerboard(5, 6, 0.05, 0.05);
  RenderOptions options;
  options.supersampling = 24;
  const TargetRenderer renderer(camera, target, options);
  const TargetPattern pattern(target);
  const cv::Mat image = renderer.render(T, 1);
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  const Eigen::Vector3d t = T.topRightCorner<3, 1>();
  const int s = 24;
  double sum_abs = 0.0, worst = 0.0;
  int n = 0;
  for (int id = 0; id < target.num_points(); id += 3) {
    Eigen::Vector2d centre;
    ASSERT_TRUE(camera->project(R * target.point(id) + t, &centre));
    for (int v = static_cast<int>(centre.y()) - 3; v <= static_cast<int>(centre.y()) + 3; ++v) {
      for (int u = static_cast<int>(centre.x()) - 3; u <= static_cast<int>(centre.x()) + 3; ++u) {
        double sum = 0.0;
        for (int j = 0; j < s; ++j) {
          for (int i = 0; i < s; ++i) {
            Eigen::Vector3d ray;
            ASSERT_TRUE(camera->unproject(Eigen::Vector2d(u - 0.5 + (i + 0.5) / s, v - 0.5 + (j + 0.5) / s), &ray));
            // Plane z_T = 0: p_T = R^T (lambda ray - t) with its z = 0.
            const Eigen::Vector3d ray_T = R.transpose() * ray, origin_T = -R.transpose() * t;
            const double lambda = -origin_T.z() / ray_T.z();
            const Eigen::Vector3d p = origin_T + lambda * ray_T;
            sum += options.black + (options.white - options.black) * pattern.albedo(p.x(), p.y());
          }
        }
        const double difference = std::abs(image.at<uint8_t>(v, u) - sum / (s * s));
        sum_abs += difference;
        worst = std::max(worst, difference);
        ++n;
      }
    }
  }
  EXPECT_LT(sum_abs / n, 0.6);  // rounding to integers alone: 0.25 on average
  EXPECT_LT(worst, 2.0);
}

TEST(Render, PixelsAreTheBoxFilteredPatternThroughFisheyes) {
  const auto equidistant = std::shared_ptr<const CameraModel>(make_camera(
      VIC_CAMERA_PINHOLE_EQUIDISTANT, {190.0, 190.0, 254.5, 255.5, 0.0034, 0.0076, -0.0045, 0.0010}, 512, 512));
  const auto double_sphere = std::shared_ptr<const CameraModel>(
      make_camera(VIC_CAMERA_DS, {-0.2, 0.6, 160.0, 160.0, 255.5, 255.5}, 512, 512));
  const Eigen::Matrix3d R = Exp(Eigen::Vector3d(0.3, -0.4, 0.2));
  const Eigen::Matrix4d T = pose(R, Eigen::Vector3d(0, 0, 0.45) - R * Eigen::Vector3d(0.125, 0.1, 0));
  expect_pixels_match_brute_force(equidistant, T);
  expect_pixels_match_brute_force(double_sphere, T);
}

// And end to end: the X-junctions found in such an image are the model's projections of the corners
// (to the refiner's accuracy).
TEST(Render, JunctionsAreTheModelsProjections) {
  const auto double_sphere = std::shared_ptr<const CameraModel>(
      make_camera(VIC_CAMERA_DS, {-0.2, 0.6, 160.0, 160.0, 255.5, 255.5}, 512, 512));
  const Target target = Target::checkerboard(5, 6, 0.05, 0.05);
  RenderOptions options;
  options.supersampling = 8;
  options.blur_sigma_px = 1.0;
  const TargetRenderer renderer(double_sphere, target, options);
  const Eigen::Matrix3d R = Exp(Eigen::Vector3d(0.3, -0.4, 0.2));
  const Eigen::Vector3d t = Eigen::Vector3d(0, 0, 0.45) - R * Eigen::Vector3d(0.125, 0.1, 0);
  const cv::Mat image = renderer.render(pose(R, t), 1);
  std::vector<Eigen::Vector2d> truth(target.num_points());
  for (int id = 0; id < target.num_points(); ++id) {
    ASSERT_TRUE(double_sphere->project(R * target.point(id) + t, &truth[id]));
  }
  double sum_sq = 0.0;
  for (int r = 0; r < target.rows; ++r) {
    for (int c = 0; c < target.cols; ++c) {
      const int id = r * target.cols + c;
      // The window: 0.6 squares along the grid's axes, from the neighbouring corners.
      JunctionWindow window;
      window.A.col(0) = c + 1 < target.cols ? truth[id + 1] - truth[id] : truth[id] - truth[id - 1];
      window.A.col(1) = r + 1 < target.rows ? truth[id + target.cols] - truth[id] : truth[id] - truth[id - target.cols];
      window.extent = 0.6;
      Eigen::Vector2d uv = truth[id] + Eigen::Vector2d(0.4, -0.3);
      ASSERT_TRUE(refine_xjunction(image, window, &uv)) << "corner " << id;
      sum_sq += (uv - truth[id]).squaredNorm();
    }
  }
  EXPECT_LT(std::sqrt(sum_sq / target.num_points()), 0.04);
}

// Rolling shutter: row v of render_rows is row v of the global-shutter image at row v's pose.
TEST(Render, RollingShutterRowsTakeTheirOwnPose) {
  const auto camera = pinhole(400.0, 199.5, 149.5, 400, 300);
  const Target target = Target::checkerboard(5, 6, 0.05, 0.05);
  const TargetRenderer renderer(camera, target, RenderOptions());
  const Eigen::Matrix3d R = Exp(Eigen::Vector3d(0.1, 0.2, 0.05));
  const Eigen::Vector3d t0 = Eigen::Vector3d(0, 0, 0.8) - R * Eigen::Vector3d(0.125, 0.1, 0);
  const Eigen::Vector3d velocity_per_row(4e-4, -1e-4, 2e-4);  // m per row
  std::vector<Eigen::Matrix4d> rows;
  for (int v = 0; v < 300; ++v) rows.push_back(pose(R, t0 + (v - 150.0) * velocity_per_row));
  const cv::Mat rolling = renderer.render_rows(rows, 1);
  const cv::Mat middle = renderer.render(rows[150], 1);
  for (int v : {100, 120, 150, 151, 180, 200}) {  // rows through the board
    const cv::Mat global = renderer.render(rows[v], 1);
    EXPECT_EQ(cv::norm(rolling.row(v), global.row(v), cv::NORM_INF), 0.0) << "row " << v;
    if (std::abs(v - 150) > 20) EXPECT_GT(cv::norm(rolling.row(v), middle.row(v), cv::NORM_INF), 50.0);
  }
}

TEST(Render, RejectsBadOptions) {
  const auto camera = pinhole(100.0, 59.5, 44.5, 120, 90);
  const Target target = Target::checkerboard(3, 4, 0.1, 0.1);
  RenderOptions options;
  options.supersampling = 0;
  EXPECT_THROW(TargetRenderer(camera, target, options), Error);
  options = RenderOptions();
  options.vignetting = 1.0;
  EXPECT_THROW(TargetRenderer(camera, target, options), Error);
  const TargetRenderer renderer(camera, target, RenderOptions());
  EXPECT_THROW(renderer.render_rows(std::vector<Eigen::Matrix4d>(10, Eigen::Matrix4d::Identity()), 1), Error);
}

}  // namespace
}  // namespace vic
