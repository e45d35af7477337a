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
      !(options.max_rms_px > 0.0) || !(options.max_pose_rms_px > 0.0) || !(options.outlier_sigmas > 0.0) ||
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
                   double radius_m, std::vector<Observation>* points, std::vector<int>* group,
                   TargetModel* model, int* dropped) {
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
  while (true) {
    if (points->size() < 4 || count_groups() < min_groups) return give_up();
    if (!model->fit(camera, *points, *group, options.max_residual_px, options.rolling_shutter, radius_m)) {
      return give_up();
    }
    const std::vector<double>& residual = model->local_residuals();
    const size_t worst =
        static_cast<size_t>(std::max_element(residual.begin(), residual.end()) - residual.begin());
    size_t kept = 0;
    if (residual[worst] > options.max_residual_px) {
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
      std::vector<double> sorted = residual;
      std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
      const double sigma = sorted[sorted.size() / 2] / 1.1774;
      const double threshold = std::max(options.min_outlier_px, options.outlier_sigmas * sigma);
      for (size_t i = 0; i < points->size(); ++i) {
        if (residual[i] > threshold) continue;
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
                       double radius_m, Detection* out) {
  out->observations.clear();
  out->rms_px = 0.0;
  TargetModel model;
  if (!fit_and_prune(camera, options, min_groups, radius_m, &points, &group, &model,
                     &out->dropped_points)) {
    out->outcome = DetectionOutcome::kTooFewTags;
    return;
  }
  auto rms = [](const std::vector<double>& r) {
    double sum_sq = 0.0;
    for (double v : r) sum_sq += v * v;
    return std::sqrt(sum_sq / static_cast<double>(r.size()));
  };
  out->rms_px = rms(model.local_residuals());
  if (out->rms_px > options.max_rms_px || rms(model.pose_residuals()) > options.max_pose_rms_px) {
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
