// Target detection in one grey image: the AprilGrid (libapriltag) or the checkerboard (OpenCV) of
// target.yaml, corners refined to sub-pixel at full resolution, ids and target positions as the
// conventions define them, and detections that disagree with a planar target seen through the
// camera model rejected and counted.
//
// The consistency check (both targets): target_model.hpp predicts every point from the target's pose
// through the camera model and the residuals of its neighbours; the model is refitted after each of
// these prunings of the points' local residuals (their disagreement with their neighbours):
//   1. gross errors: while the largest exceeds max_residual_px, its whole group (a tag, or a
//      checkerboard corner) is dropped;
//   2. outliers: points whose local residual exceeds both min_outlier_px and outlier_sigmas times
//      the frame's own noise (sigma per axis estimated as median local residual / 1.1774).
// The frame is then rejected when too little of the target is left (fewer than min_tags tags; a
// quarter of a checkerboard's corners dropped), when the RMS local residual exceeds max_rms_px, or
// when the pose alone misses the points by an RMS above max_pose_rms_px (a wrong camera model or
// target geometry).
#pragma once

#include <memory>
#include <vector>

#include <opencv2/core.hpp>

#include "detect/target_model.hpp"
#include "models/camera.hpp"
#include "models/dataset.hpp"
#include "models/target.hpp"

namespace vic {

struct DetectOptions {
  int min_tags = 4;              // AprilGrid: fewer accepted tags reject the frame
  int max_hamming = 1;           // AprilGrid: code bits libapriltag may correct (0..2)
  float quad_decimate = 3.0f;    // AprilGrid: tags are sought on the image decimated by this,
  float fallback_decimate = 2.0f;  // and by this when that finds none of the grid's (0: never)
  bool rolling_shutter = true;   // the consistency model lets each image row have its own pose
  bool refine_corners = true;    // X-junction refinement (false: the corners as libapriltag or
                                 // OpenCV report them, in our pixel convention)
  double max_residual_px = 2.0;  // pose-fit residual above which a tag / corner is dropped
  double outlier_sigmas = 5.0;   // ... and above which times the frame's noise a point is dropped,
  double min_outlier_px = 0.5;   // when it also exceeds this
  double max_rms_px = 1.0;       // RMS local residual above which the frame is rejected
  double max_pose_rms_px = 3.0;  // RMS residual of the pose alone above which it is rejected
};

enum class DetectionOutcome {
  kAccepted,      // observations hold the target's points
  kNoTarget,      // nothing of the target found
  kTooFewTags,    // found, but too little of it survived the checks (rejected)
  kInconsistent,  // found, but the pose fit's RMS residual is too large (rejected)
};

struct Detection {
  DetectionOutcome outcome = DetectionOutcome::kNoTarget;
  std::vector<Observation> observations;  // accepted points, increasing point_id
  int dropped_points = 0;  // points found but dropped: duplicate tag ids, refinement lost, residual
  double rms_px = 0.0;     // RMS local residual of the accepted points (target_model.hpp)
};

class TargetDetector {
 public:
  virtual ~TargetDetector() = default;
  // gray: CV_8UC1 of the camera's resolution (else vic::Error(VIC_ERROR_BAD_INPUT)). Not
  // thread-safe: use one detector per thread.
  virtual Detection detect(const cv::Mat& gray) = 0;
};

// Throws vic::Error(VIC_ERROR_BAD_INPUT) for an invalid target or options.
std::unique_ptr<TargetDetector> make_target_detector(const Target& target,
                                                     std::shared_ptr<const CameraModel> camera,
                                                     const DetectOptions& options = {});

// AprilTag 3 reports positions with the top-left pixel's centre at (0.5, 0.5); ours is at (0, 0).
inline Eigen::Vector2d pixel_from_apriltag(const double p[2]) {
  return Eigen::Vector2d(p[0] - 0.5, p[1] - 0.5);
}

namespace detail {

// The pruning half of the consistency check (1. and 2. of this file's comment; dropped points
// counted in *dropped); radius_m: the neighbourhood of target_model.hpp. *model is left fitted to
// the surviving points. False, with *points emptied, when fewer than 4 points or min_groups groups
// remain or no pose fits.
bool fit_and_prune(const CameraModel& camera, const DetectOptions& options, int min_groups,
                   double radius_m, std::vector<Observation>* points, std::vector<int>* group,
                   TargetModel* model, int* dropped);
// The whole check: fit_and_prune, then the RMS tests; fills out->outcome, observations (sorted by
// id), rms_px (RMS local residual) and adds to dropped_points.
void check_consistency(const CameraModel& camera, const DetectOptions& options,
                       std::vector<Observation> points, std::vector<int> group, int min_groups,
                       double radius_m, Detection* out);
// Throws unless gray is CV_8UC1 of the camera's size.
void require_image(const cv::Mat& gray, const CameraModel& camera);

}  // namespace detail
}  // namespace vic
