#include "detect/detector.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/error.hpp"
#include "detect/aprilgrid_detector.hpp"
#include "detect/checkerboard_detector.hpp"

namespace vic {

std::unique_ptr<TargetDetector> make_target_detector(const Target& target,
                                                     std::shared_ptr<const CameraModel> camera,
                                                     const DetectOptions& options) {
  if (!camera) throw Error(VIC_ERROR_BAD_INPUT, "target detection needs the camera model");
  target.validate();
  if (options.min_tags < 1 || options.max_hamming < 0 || options.max_hamming > 2 ||
      !(options.quad_decimate >= 1.0f) ||
      !(options.fallback_decimate == 0.0f || options.fallback_decimate >= 1.0f) || !(options.max_residual_px > 0.0) ||
      !(options.max_rms_px > 0.0) || !(options.outlier_sigmas > 0.0) ||
      !(options.min_outlier_px >= 0.0)) {
    throw Error(VIC_ERROR_BAD_INPUT,
                "detection options: min_tags >= 1, max_hamming 0..2, decimation factors >= 1 and "
                "positive residual bounds are required");
  }
  if (target.type == VIC_TARGET_APRILGRID) {
    return std::make_unique<AprilGridDetector>(target, std::move(camera), options);
  }
  return std::make_unique<CheckerboardDetector>(target, std::move(camera), options);
}

namespace detail {
namespace {

constexpr size_t kMinPointsForNoise = 8;  // fewer points give no useful noise estimate

}  // namespace

void require_image(const cv::Mat& gray, const CameraModel& camera) {
  if (gray.type() != CV_8UC1 || gray.cols != camera.width() || gray.rows != camera.height()) {
    throw Error(VIC_ERROR_BAD_INPUT,
                "the image is " + std::to_string(gray.cols) + "x" + std::to_string(gray.rows) +
                    (gray.type() == CV_8UC1 ? "" : " and not 8-bit grey") +
                    "; the camera's resolution is " + std::to_string(camera.width()) + "x" +
                    std::to_string(camera.height()));
  }
}

bool fit_and_prune(const CameraModel& camera, const DetectOptions& options, int min_groups,
                   std::vector<Observation>* points, std::vector<int>* group, PlanePose* pose,
                   std::vector<double>* residual_px, int* dropped) {
  auto count_groups = [&]() {
    std::vector<int> g = *group;
    std::sort(g.begin(), g.end());
    return static_cast<int>(std::unique(g.begin(), g.end()) - g.begin());
  };
  auto give_up = [&]() {
    *dropped += static_cast<int>(points->size());
    points->clear();
    group->clear();
    return false;
  };
  std::vector<Eigen::Vector3d> p_T;
  std::vector<Eigen::Vector2d> uv;
  while (true) {
    if (points->size() < 4 || count_groups() < min_groups) return give_up();
    p_T.clear();
    uv.clear();
    for (const Observation& o : *points) {
      p_T.push_back(o.p_T);
      uv.push_back(o.uv);
    }
    if (!fit_plane_pose(camera, p_T, uv, options.max_residual_px, pose, residual_px)) {
      return give_up();
    }
    const size_t worst = static_cast<size_t>(
        std::max_element(residual_px->begin(), residual_px->end()) - residual_px->begin());
    size_t kept = 0;
    if ((*residual_px)[worst] > options.max_residual_px) {
      // A gross error: drop the worst point's whole group (a tag with a wrong id, clutter).
      const int bad = (*group)[worst];
      for (size_t i = 0; i < points->size(); ++i) {
        if ((*group)[i] == bad) continue;
        (*points)[kept] = (*points)[i];
        (*group)[kept] = (*group)[i];
        ++kept;
      }
    } else {
      // Points far above the frame's own noise (a corner next to an occlusion, a smudge): the
      // residual norm of 2D Gaussian noise of sigma per axis has median 1.1774 sigma.
      if (points->size() < kMinPointsForNoise) return true;
      std::vector<double> sorted = *residual_px;
      std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
      const double sigma = sorted[sorted.size() / 2] / 1.1774;
      const double threshold = std::max(options.min_outlier_px, options.outlier_sigmas * sigma);
      for (size_t i = 0; i < points->size(); ++i) {
        if ((*residual_px)[i] > threshold) continue;
        (*points)[kept] = (*points)[i];
        (*group)[kept] = (*group)[i];
        ++kept;
      }
      if (kept == points->size()) return true;
    }
    *dropped += static_cast<int>(points->size() - kept);
    points->resize(kept);
    group->resize(kept);
  }
}

void check_consistency(const CameraModel& camera, const DetectOptions& options,
                       std::vector<Observation> points, std::vector<int> group, int min_groups,
                       Detection* out) {
  out->observations.clear();
  out->rms_px = 0.0;
  PlanePose pose;
  std::vector<double> residual;
  if (!fit_and_prune(camera, options, min_groups, &points, &group, &pose, &residual,
                     &out->dropped_points)) {
    out->outcome = DetectionOutcome::kTooFewTags;
    return;
  }
  double sum_sq = 0.0;
  for (double r : residual) sum_sq += r * r;
  out->rms_px = std::sqrt(sum_sq / static_cast<double>(residual.size()));
  if (out->rms_px > options.max_rms_px) {
    out->outcome = DetectionOutcome::kInconsistent;
    out->dropped_points += static_cast<int>(points.size());
    return;
  }
  std::sort(points.begin(), points.end(),
            [](const Observation& a, const Observation& b) { return a.point_id < b.point_id; });
  out->observations = std::move(points);
  out->outcome = DetectionOutcome::kAccepted;
}

}  // namespace detail
}  // namespace vic
