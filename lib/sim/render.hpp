// Renders what a camera sees of the printed calibration target: the pattern of render_pattern.hpp
// texture-mapped through any camera model, for testing detection (and `vic simulate --images`).
//
// Image formation, per pixel (the top-left pixel's centre at (0, 0), pixel (u, v) the unit square
// around it):
//   1. The pixel's area is integrated by a box filter: each pixel corner is unprojected to a
//      bearing once per camera (cached), intersected with the target plane z = 0 at the row's pose,
//      and mapped to the pattern's constant-albedo rectangle. A pixel whose four corners fall in one
//      rectangle takes its albedo; any other pixel averages s x s sub-pixel samples (supersampling),
//      each a bearing interpolated bilinearly between the pixel's corners. Grey level:
//      black + (white - black) albedo on the paper, `background` off it or behind the camera.
//   2. Optical blur: a Gaussian of blur_sigma_px (px).
//   3. Vignetting: gain 1 - vignetting (r / r_corner)^2, r the distance to the image centre.
//   4. Additive Gaussian noise of noise_sigma grey levels (sim/random_stream.hpp, stream
//      kImageNoise of the frame's seed), then rounding and clamping to 8 bits.
// Rolling shutter: render_rows takes one pose per image row (row v exposed at
// t_stamp + (v - H/2) line_delay, conventions "Time"); render takes one pose for all rows.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include <opencv2/core.hpp>

#include "models/camera.hpp"
#include "models/target.hpp"
#include "sim/render_pattern.hpp"

namespace vic {

struct RenderOptions {
  int supersampling = 4;       // s: s x s samples in each pixel crossed by an edge (>= 1)
  double blur_sigma_px = 0.0;  // optical blur (px); 0: none
  double noise_sigma = 0.0;    // grey levels; 0: none
  double vignetting = 0.0;     // fraction of brightness lost at the image corners, in [0, 1)
  double black = 20.0;         // grey level of the print's black
  double white = 220.0;        // grey level of the paper
  double background = 100.0;   // grey level off the paper
  double margin_m = -1.0;      // white paper beyond the black squares (< 0: TargetPattern's default)
};

class TargetRenderer {
 public:
  // Throws vic::Error(VIC_ERROR_BAD_INPUT) for invalid options or target.
  TargetRenderer(std::shared_ptr<const CameraModel> camera, const Target& target,
                 const RenderOptions& options);

  // A global-shutter image (camera width x height, CV_8UC1) of the target at T_cam_target
  // (p_cam = R p_target + t). noise_seed seeds the frame's noise. Thread-safe (const).
  cv::Mat render(const Eigen::Matrix4d& T_cam_target, uint64_t noise_seed) const;
  // Rolling shutter: row v seen at T_cam_target_rows[v] (one pose per image row).
  cv::Mat render_rows(const std::vector<Eigen::Matrix4d>& T_cam_target_rows,
                      uint64_t noise_seed) const;

  const CameraModel& camera() const { return *camera_; }

 private:
  struct RowScratch;
  // Shades image row v at pose T into `row` (width floats, grey levels before blur and noise).
  void shade_row(int v, const Eigen::Matrix4d& T, RowScratch& scratch, float* row) const;
  // Blur, vignetting, noise and quantisation of a shaded float image.
  cv::Mat finish(cv::Mat& grey, uint64_t noise_seed) const;

  std::shared_ptr<const CameraModel> camera_;
  TargetPattern pattern_;
  RenderOptions options_;
  int width_, height_;
  // Bearings of the pixel corners (u - 0.5, v - 0.5), (width + 1) x (height + 1), row-major;
  // valid_[k] = 0 where the model has no preimage.
  std::vector<Eigen::Vector3d> corner_bearings_;
  std::vector<uint8_t> valid_;
};

}  // namespace vic
