// Detection over a dataset's images: mav0/camN/data.csv names the images (in mav0/camN/data/),
// every image is read and searched for the target, and the camera's frames become the accepted
// detections (conventions "Dataset folder": corners.csv holds one row per detected point).
//
// Frames run in parallel, one detector per thread, each thread taking the next image in order; the
// result is assembled in image order, so it does not depend on the number of threads.
#pragma once

#include <cstddef>
#include <functional>
#include <string>

#include "detect/detector.hpp"
#include "models/dataset.hpp"

namespace vic {

struct CameraDetectionStats {
  size_t images = 0;           // images named in data.csv
  size_t frames = 0;           // frames with an accepted detection
  size_t corners = 0;          // points in them
  size_t rejected_frames = 0;  // target found but rejected (too little of it, or inconsistent)
  size_t dropped_points = 0;   // points found but dropped (frames rejected or not)
  size_t blank_images = 0;     // images of a single grey level (all black, ...)
};

// Progress of detect_camera: the number of images done so far out of the camera's total, called on
// detect_camera's own thread (the workers only count), with done increasing, the last call with
// done == total when every image was read. It must not throw.
using DetectProgress = std::function<void(size_t done, size_t total)>;

// Detects the target in every image of camera `camera` and replaces the camera's frames by the
// detections. threads: worker threads (0: one per core). Throws vic::Error(VIC_ERROR_BAD_INPUT,
// "FILE: reason") for a missing or unreadable image or one whose size is not the camera's
// resolution (the first such image in data.csv's order), and when the dataset has no target or the
// camera no images or folder; the camera's frames are then unchanged.
CameraDetectionStats detect_camera(Dataset* dataset, size_t camera, const DetectOptions& options,
                                   int threads, const DetectProgress& progress = nullptr);

// Reads an image as 8-bit grey (colour converted, 16-bit scaled by 1/256). Throws
// vic::Error(VIC_ERROR_BAD_INPUT, "PATH: reason") when it is missing or cannot be decoded.
cv::Mat read_gray_image(const std::string& path);

}  // namespace vic
