// Detection from the command line (`vic detect`, `vic calibrate`): one camera's images through
// vic_detect_dataset_with_progress, with a progress line on stderr every kProgressImages images
// (and at the end) when asked for (--verbose) or when stderr is a terminal; stdout stays clean.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <iostream>
#include <string>

#include "vic/vic.hpp"

namespace vic::cli {

constexpr size_t kProgressImages = 100;

struct DetectProgressLine {
  std::string camera;
  size_t next = kProgressImages;  // the count at which the next line is due
};

inline void print_detect_progress(void* user, size_t done, size_t total) {
  DetectProgressLine* line = static_cast<DetectProgressLine*>(user);
  if (done < line->next && done != total) return;
  std::cerr << line->camera << ": " << done << "/" << total << " images" << std::endl;
  line->next = (done / kProgressImages + 1) * kProgressImages;
}

// Detects the target in camera `camera`'s images (vic.h "Target detection"): corners_csv nullptr
// keeps the detections in memory only. counts: VIC_DETECT_NUM_COUNTS values. Throws StatusError.
inline void detect_camera_images(const DatasetHandle& dataset, size_t camera, bool redetect, int threads,
                                 const char* corners_csv, bool verbose, size_t* counts) {
  DetectProgressLine line{dataset.camera(camera).name};
  const bool show = verbose || isatty(STDERR_FILENO) != 0;
  const vic_status status = vic_detect_dataset_with_progress(
      dataset.get(), camera, redetect ? 1 : 0, threads, corners_csv, show ? print_detect_progress : nullptr, &line,
      VIC_DETECT_NUM_COUNTS, counts);
  if (status != VIC_OK) throw StatusError(status, vic_dataset_errmsg(dataset.get()));
}

}  // namespace vic::cli
