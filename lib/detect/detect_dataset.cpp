#include "detect/detect_dataset.hpp"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <exception>
#include <filesystem>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/error.hpp"

namespace vic {
namespace {

// Spread of grey levels below which an image is blank.
constexpr double kBlankSpread = 4.0;

struct ImageResult {
  Detection detection;
  bool blank = false;
  std::exception_ptr error;
};

}  // namespace

cv::Mat read_gray_image(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw_bad_input(path, 0, std::filesystem::exists(path, ec) ? "not a file" : "no such image");
  }
  cv::Mat image = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (image.empty()) throw_bad_input(path, 0, "cannot read the image (unknown or damaged format)");
  if (image.depth() == CV_16U) {
    image.convertTo(image, CV_8U, 1.0 / 256.0);
  } else if (image.depth() != CV_8U) {
    throw_bad_input(path, 0, "the image is neither 8- nor 16-bit");
  }
  if (image.channels() == 3) {
    cv::cvtColor(image, image, cv::COLOR_BGR2GRAY);
  } else if (image.channels() == 4) {
    cv::cvtColor(image, image, cv::COLOR_BGRA2GRAY);
  } else if (image.channels() != 1) {
    throw_bad_input(path, 0, "the image has " + std::to_string(image.channels()) + " channels");
  }
  return image;
}

CameraDetectionStats detect_camera(Dataset* dataset, size_t camera, const DetectOptions& options,
                                   int threads, const DetectProgress& progress) {
  if (camera >= dataset->cameras.size()) {
    throw Error(VIC_ERROR_INVALID_ARGUMENT, "camera " + std::to_string(camera) + " does not exist");
  }
  CameraStream& stream = dataset->cameras[camera];
  if (!dataset->has_target) {
    throw_bad_input(dataset->root, 0, "no target to detect: target.yaml is missing (give --target)");
  }
  if (stream.images.empty() || stream.folder.empty()) {
    throw_bad_input(stream.folder.empty() ? stream.name : stream.folder + "/data.csv", 0,
                    "no images to detect the target in");
  }
  const std::string image_folder = (std::filesystem::path(stream.folder) / "data").string();
  const size_t n = stream.images.size();
  std::vector<ImageResult> results(n);
  std::atomic<size_t> next{0};
  std::atomic<size_t> first_error{n};  // workers stop taking images after the first failure
  // Images done, for the progress: counted by the workers, reported by this thread.
  std::mutex done_mutex;
  std::condition_variable done_changed;
  size_t done = 0;

  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const size_t n_threads =
      std::min<size_t>(n, threads > 0 ? static_cast<size_t>(threads) : cores);
  std::vector<std::unique_ptr<TargetDetector>> detectors;
  for (size_t t = 0; t < n_threads; ++t) {
    detectors.push_back(make_target_detector(dataset->target, stream.model, options));
  }

  auto work = [&](TargetDetector* detector) {
    while (true) {
      const size_t i = next.fetch_add(1);
      if (i >= n || i > first_error.load()) return;
      ImageResult& r = results[i];
      struct CountDone {  // whichever way the image's work ends
        std::mutex& mutex;
        std::condition_variable& changed;
        size_t& done;
        ~CountDone() {
          {
            const std::lock_guard<std::mutex> lock(mutex);
            ++done;
          }
          changed.notify_one();
        }
      } count_done{done_mutex, done_changed, done};
      try {
        const std::string path =
            (std::filesystem::path(image_folder) / stream.images[i].filename).string();
        const cv::Mat gray = read_gray_image(path);
        if (gray.cols != stream.model->width() || gray.rows != stream.model->height()) {
          throw_bad_input(path, 0,
                          "the image is " + std::to_string(gray.cols) + "x" +
                              std::to_string(gray.rows) + " but " + stream.name + " is " +
                              std::to_string(stream.model->width()) + "x" +
                              std::to_string(stream.model->height()) + " in the camchain");
        }
        double lo, hi;
        cv::minMaxLoc(gray, &lo, &hi);
        if (hi - lo < kBlankSpread) {
          r.blank = true;
          continue;
        }
        r.detection = detector->detect(gray);
      } catch (...) {
        r.error = std::current_exception();
        size_t expected = first_error.load();
        while (i < expected && !first_error.compare_exchange_weak(expected, i)) {
        }
      }
    }
  };
  std::vector<std::thread> pool;
  if (progress) {
    // Every detector on a worker; this thread reports (the callback runs on the caller's thread).
    for (size_t t = 0; t < n_threads; ++t) pool.emplace_back(work, detectors[t].get());
    size_t reported = 0;
    std::unique_lock<std::mutex> lock(done_mutex);
    while (reported < n && first_error.load() == n) {
      done_changed.wait(lock, [&] { return done != reported || first_error.load() != n; });
      if (first_error.load() != n) break;
      reported = done;
      lock.unlock();
      progress(reported, n);
      lock.lock();
    }
  } else {
    for (size_t t = 1; t < n_threads; ++t) pool.emplace_back(work, detectors[t].get());
    work(detectors[0].get());
  }
  for (std::thread& t : pool) t.join();
  for (const ImageResult& r : results) {
    if (r.error) std::rethrow_exception(r.error);
  }

  CameraDetectionStats stats;
  stats.images = n;
  std::vector<Frame> frames;
  for (size_t i = 0; i < n; ++i) {
    ImageResult& r = results[i];
    if (r.blank) {
      ++stats.blank_images;
      continue;
    }
    stats.dropped_points += static_cast<size_t>(r.detection.dropped_points);
    if (r.detection.outcome == DetectionOutcome::kTooFewTags ||
        r.detection.outcome == DetectionOutcome::kInconsistent) {
      ++stats.rejected_frames;
    }
    if (r.detection.outcome != DetectionOutcome::kAccepted) continue;
    Frame frame;
    frame.t_ns = stream.images[i].t_ns;
    frame.observations = std::move(r.detection.observations);
    stats.corners += frame.observations.size();
    frames.push_back(std::move(frame));
  }
  stats.frames = frames.size();
  stream.frames = std::move(frames);
  return stats;
}

}  // namespace vic
