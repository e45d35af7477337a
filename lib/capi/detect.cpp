// Target detection (vic.h "Target detection"): one image buffer, or a dataset's images to
// corners.csv (lib/detect).
#include <algorithm>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "capi/handles.hpp"
#include "detect/detect_dataset.hpp"
#include "detect/detector.hpp"
#include "io/euroc.hpp"

using vic::capi::guard;
using vic::capi::in_context;
using vic::capi::require_index;
using vic::capi::require_non_null;
using vic::capi::slot_of;
using vic::capi::throw_invalid_argument;

namespace {

const vic::CameraStream& camera_with_target(const char* function, const vic::Dataset& data,
                                            size_t camera) {
  require_index(function, camera, data.cameras.size(), "camera");
  const vic::CameraStream& stream = data.cameras[camera];
  if (!stream.model) throw_invalid_argument(function, "camera " + std::to_string(camera) + " has no model");
  if (!data.has_target) {
    throw vic::Error(VIC_ERROR_BAD_INPUT, std::string(function) + ": the dataset has no target");
  }
  return stream;
}

}  // namespace

extern "C" {

size_t vic_target_point_count(const vic_dataset* dataset) {
  if (dataset == nullptr || !dataset->dataset.has_target) return 0;
  return static_cast<size_t>(dataset->dataset.target.num_points());
}

size_t vic_detect_num_counts(void) { return VIC_DETECT_NUM_COUNTS; }

vic_status vic_detect_image(const vic_dataset* dataset, size_t camera, const uint8_t* gray, int width,
                            int height, size_t stride, size_t capacity, int32_t* point_ids, double* uv,
                            double* p_target, size_t* n_points) {
  return guard(slot_of(dataset), __func__, [&](const char* fn) {
    require_non_null(fn, n_points, "n_points");
    *n_points = 0;
    require_non_null(fn, dataset, "dataset");
    require_non_null(fn, gray, "gray");
    const vic::Dataset& data = dataset->dataset;
    const vic::CameraStream& stream = camera_with_target(fn, data, camera);
    if (width <= 0 || height <= 0 || stride < static_cast<size_t>(width)) {
      throw_invalid_argument(fn, "width and height must be positive and stride >= width");
    }
    const size_t needed = static_cast<size_t>(data.target.num_points());
    if (capacity < needed) {
      *n_points = needed;
      throw_invalid_argument(fn, "capacity " + std::to_string(capacity) + " is below the target's " +
                                     std::to_string(needed) + " points");
    }
    // A view of the caller's pixels; detection only reads them.
    const cv::Mat image(height, width, CV_8UC1, const_cast<uint8_t*>(gray), stride);
    const vic::Detection detection = in_context(fn, [&] {
      return vic::make_target_detector(data.target, stream.model)->detect(image);
    });
    const std::vector<vic::Observation>& points = detection.observations;
    for (size_t i = 0; i < points.size(); ++i) {
      if (point_ids != nullptr) point_ids[i] = points[i].point_id;
      if (uv != nullptr) {
        uv[2 * i] = points[i].uv.x();
        uv[2 * i + 1] = points[i].uv.y();
      }
      if (p_target != nullptr) {
        for (int k = 0; k < 3; ++k) p_target[3 * i + k] = points[i].p_T[k];
      }
    }
    *n_points = points.size();
  });
}

size_t vic_dataset_image_count(const vic_dataset* dataset, size_t camera) {
  if (dataset == nullptr || camera >= dataset->dataset.cameras.size()) return 0;
  return dataset->dataset.cameras[camera].images.size();
}

vic_status vic_detect_dataset(vic_dataset* dataset, size_t camera, int redetect, int threads,
                              const char* corners_csv, size_t n_counts, size_t* counts) {
  return vic_detect_dataset_with_progress(dataset, camera, redetect, threads, corners_csv, nullptr, nullptr,
                                          n_counts, counts);
}

vic_status vic_detect_dataset_with_progress(vic_dataset* dataset, size_t camera, int redetect, int threads,
                                            const char* corners_csv, vic_detect_progress_fn progress,
                                            void* user, size_t n_counts, size_t* counts) {
  return guard(slot_of(dataset), __func__, [&](const char* fn) {
    require_non_null(fn, dataset, "dataset");
    if (n_counts > 0) require_non_null(fn, counts, "counts");
    if (threads < 0) throw_invalid_argument(fn, "threads is negative");
    if (corners_csv != nullptr && corners_csv[0] == '\0') throw_invalid_argument(fn, "corners_csv is empty");
    vic::Dataset& data = dataset->dataset;
    camera_with_target(fn, data, camera);
    vic::CameraStream& stream = data.cameras[camera];
    size_t values[VIC_DETECT_NUM_COUNTS] = {};
    if (!redetect && !stream.frames.empty()) {
      values[VIC_DETECT_IMAGES] = stream.images.size();
      values[VIC_DETECT_FRAMES] = stream.frames.size();
      for (const vic::Frame& frame : stream.frames) values[VIC_DETECT_CORNERS] += frame.observations.size();
      values[VIC_DETECT_KEPT] = 1;
    } else {
      std::vector<vic::Frame> previous = stream.frames;
      vic::DetectProgress report;
      if (progress != nullptr) report = [&](size_t done, size_t total) { progress(user, done, total); };
      const vic::CameraDetectionStats stats =
          vic::detect_camera(&data, camera, vic::DetectOptions(), threads, report);  // "FILE: reason" errors
      if (corners_csv != nullptr) {
        try {
          vic::write_corners_csv(stream, &data.target, corners_csv);
        } catch (...) {
          stream.frames = std::move(previous);  // the dataset stays as it was
          throw;
        }
      }
      values[VIC_DETECT_IMAGES] = stats.images;
      values[VIC_DETECT_FRAMES] = stats.frames;
      values[VIC_DETECT_CORNERS] = stats.corners;
      values[VIC_DETECT_REJECTED_FRAMES] = stats.rejected_frames;
      values[VIC_DETECT_DROPPED_POINTS] = stats.dropped_points;
      values[VIC_DETECT_BLANK_IMAGES] = stats.blank_images;
    }
    std::copy(values, values + std::min<size_t>(n_counts, VIC_DETECT_NUM_COUNTS), counts);
  });
}

}  // extern "C"
