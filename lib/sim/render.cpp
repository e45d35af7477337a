#include "sim/render.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <opencv2/imgproc.hpp>

#include "common/error.hpp"
#include "sim/random_stream.hpp"

namespace vic {
namespace {

// The plane z = 0 of the target in camera coordinates at one pose: a bearing d meets it at
// lambda d, lambda = (n . t) / (n . d), whose target coordinates are x = lambda (r1 . d) - r1 . t,
// y = lambda (r2 . d) - r2 . t (r1, r2, n the columns of R_cam_target).
struct PlaneAtPose {
  explicit PlaneAtPose(const Eigen::Matrix4d& T) {
    const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
    const Eigen::Vector3d t = T.topRightCorner<3, 1>();
    r1 = R.col(0);
    r2 = R.col(1);
    n = R.col(2);
    n_t = n.dot(t);
    r1_t = r1.dot(t);
    r2_t = r2.dot(t);
  }
  Eigen::Vector3d r1, r2, n;
  double n_t, r1_t, r2_t;
};

// The three dot products of one bearing that locate its ray's hit on the plane.
struct RayDots {
  double nd = 0.0, ad = 0.0, bd = 0.0;
};

}  // namespace

// Per-frame buffers: the corner lines above (0) and below (1) the row being shaded.
struct TargetRenderer::RowScratch {
  std::vector<RayDots> dots[2];
  std::vector<int32_t> regions[2];
};

namespace {

// Target coordinates of the ray's hit; false when the plane is behind the camera along the ray.
inline bool hit(const PlaneAtPose& P, const RayDots& r, double* x, double* y) {
  if (!(std::abs(r.nd) > 1e-12)) return false;
  const double lambda = P.n_t / r.nd;
  if (!(lambda > 0.0)) return false;
  *x = lambda * r.ad - P.r1_t;
  *y = lambda * r.bd - P.r2_t;
  return true;
}

}  // namespace

TargetRenderer::TargetRenderer(std::shared_ptr<const CameraModel> camera, const Target& target,
                               const RenderOptions& options)
    : camera_(std::move(camera)), pattern_(target, options.margin_m), options_(options) {
  if (!camera_) throw Error(VIC_ERROR_BAD_INPUT, "renderer: no camera model");
  if (options_.supersampling < 1 || options_.supersampling > 64) {
    throw Error(VIC_ERROR_BAD_INPUT, "renderer: supersampling must be in [1, 64]");
  }
  if (!(options_.blur_sigma_px >= 0.0) || !(options_.noise_sigma >= 0.0) ||
      !(options_.vignetting >= 0.0 && options_.vignetting < 1.0)) {
    throw Error(VIC_ERROR_BAD_INPUT,
                "renderer: blur and noise must be >= 0 and vignetting in [0, 1)");
  }
  width_ = camera_->width();
  height_ = camera_->height();
  const size_t n = static_cast<size_t>(width_ + 1) * static_cast<size_t>(height_ + 1);
  corner_bearings_.assign(n, Eigen::Vector3d::Zero());
  valid_.assign(n, 0);
  for (int y = 0; y <= height_; ++y) {
    for (int x = 0; x <= width_; ++x) {
      const size_t k = static_cast<size_t>(y) * (width_ + 1) + x;
      Eigen::Vector3d bearing;
      if (camera_->unproject(Eigen::Vector2d(x - 0.5, y - 0.5), &bearing) && bearing.allFinite()) {
        corner_bearings_[k] = bearing;
        valid_[k] = 1;
      }
    }
  }
}

void TargetRenderer::shade_row(int v, const Eigen::Matrix4d& T, RowScratch& scratch,
                               float* row) const {
  const PlaneAtPose P(T);
  const int W = width_;
  const int32_t kInvalid = -2;
  const float black = static_cast<float>(options_.black);
  const float contrast = static_cast<float>(options_.white - options_.black);
  const float background = static_cast<float>(options_.background);
  auto grey_of = [&](float albedo) {
    return albedo == TargetPattern::kOffPaper ? background : black + contrast * albedo;
  };

  // The corner lines above (0) and below (1) the row: ray dots and pattern regions.
  std::vector<RayDots>* dots = scratch.dots;
  std::vector<int32_t>* regions = scratch.regions;
  for (int line = 0; line < 2; ++line) {
    dots[line].resize(W + 1);
    regions[line].resize(W + 1);
    const size_t base = static_cast<size_t>(v + line) * (W + 1);
    for (int x = 0; x <= W; ++x) {
      RayDots& r = dots[line][x];
      if (!valid_[base + x]) {
        regions[line][x] = kInvalid;
        continue;
      }
      const Eigen::Vector3d& d = corner_bearings_[base + x];
      r.nd = P.n.dot(d);
      r.ad = P.r1.dot(d);
      r.bd = P.r2.dot(d);
      double px, py;
      regions[line][x] = hit(P, r, &px, &py) ? pattern_.region(px, py) : kInvalid;
    }
  }

  const int s = options_.supersampling;
  const double inv_s = 1.0 / s;
  for (int u = 0; u < W; ++u) {
    const int32_t r00 = regions[0][u], r10 = regions[0][u + 1];
    const int32_t r01 = regions[1][u], r11 = regions[1][u + 1];
    if (r00 == kInvalid || r10 == kInvalid || r01 == kInvalid || r11 == kInvalid) {
      row[u] = background;  // outside the model's domain or the plane behind the camera
      continue;
    }
    if (r00 == r10 && r00 == r01 && r00 == r11) {
      row[u] = grey_of(pattern_.albedo_of_region(r00));
      continue;
    }
    const RayDots &d00 = dots[0][u], &d10 = dots[0][u + 1];
    const RayDots &d01 = dots[1][u], &d11 = dots[1][u + 1];
    double sum = 0.0;
    for (int j = 0; j < s; ++j) {
      const double fy = (j + 0.5) * inv_s;
      for (int i = 0; i < s; ++i) {
        const double fx = (i + 0.5) * inv_s;
        const double w00 = (1 - fx) * (1 - fy), w10 = fx * (1 - fy);
        const double w01 = (1 - fx) * fy, w11 = fx * fy;
        RayDots r;
        r.nd = w00 * d00.nd + w10 * d10.nd + w01 * d01.nd + w11 * d11.nd;
        r.ad = w00 * d00.ad + w10 * d10.ad + w01 * d01.ad + w11 * d11.ad;
        r.bd = w00 * d00.bd + w10 * d10.bd + w01 * d01.bd + w11 * d11.bd;
        double px, py;
        sum += hit(P, r, &px, &py) ? grey_of(pattern_.albedo(px, py)) : background;
      }
    }
    row[u] = static_cast<float>(sum * inv_s * inv_s);
  }
}

cv::Mat TargetRenderer::render(const Eigen::Matrix4d& T_cam_target, uint64_t noise_seed) const {
  cv::Mat grey(height_, width_, CV_32F);
  RowScratch scratch;
  for (int v = 0; v < height_; ++v) shade_row(v, T_cam_target, scratch, grey.ptr<float>(v));
  return finish(grey, noise_seed);
}

cv::Mat TargetRenderer::render_rows(const std::vector<Eigen::Matrix4d>& T_cam_target_rows,
                                    uint64_t noise_seed) const {
  if (T_cam_target_rows.size() != static_cast<size_t>(height_)) {
    throw Error(VIC_ERROR_BAD_INPUT, "renderer: " + std::to_string(T_cam_target_rows.size()) +
                                         " row poses for an image of " + std::to_string(height_) +
                                         " rows");
  }
  cv::Mat grey(height_, width_, CV_32F);
  RowScratch scratch;
  for (int v = 0; v < height_; ++v) {
    shade_row(v, T_cam_target_rows[v], scratch, grey.ptr<float>(v));
  }
  return finish(grey, noise_seed);
}

cv::Mat TargetRenderer::finish(cv::Mat& grey, uint64_t noise_seed) const {
  if (options_.blur_sigma_px > 0.0) {
    cv::GaussianBlur(grey, grey, cv::Size(0, 0), options_.blur_sigma_px, options_.blur_sigma_px,
                     cv::BORDER_REFLECT);
  }
  const double cu = 0.5 * (width_ - 1), cv_ = 0.5 * (height_ - 1);
  const double inv_r2_corner = 1.0 / (cu * cu + cv_ * cv_);
  RandomStream noise(noise_seed, SimStream::kImageNoise);
  cv::Mat out(height_, width_, CV_8UC1);
  for (int v = 0; v < height_; ++v) {
    const float* in = grey.ptr<float>(v);
    uint8_t* o = out.ptr<uint8_t>(v);
    for (int u = 0; u < width_; ++u) {
      double value = in[u];
      if (options_.vignetting > 0.0) {
        const double r2 = ((u - cu) * (u - cu) + (v - cv_) * (v - cv_)) * inv_r2_corner;
        value *= 1.0 - options_.vignetting * r2;
      }
      if (options_.noise_sigma > 0.0) value += options_.noise_sigma * noise.normal();
      o[u] = static_cast<uint8_t>(std::clamp(std::lround(value), 0L, 255L));
    }
  }
  return out;
}

}  // namespace vic
