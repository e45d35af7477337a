#include "sim/render_frames.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <thread>

#include <opencv2/imgcodecs.hpp>

#include "common/error.hpp"
#include "io/atomic_file.hpp"
#include "sim/render.hpp"

namespace vic {
namespace {

// T_cam_target = T_W_C^-1 T_W_T.
Eigen::Matrix4d cam_from_target(const Eigen::Matrix4d& T_W_C, const Eigen::Matrix4d& T_W_T) {
  const Eigen::Matrix3d R_C_W = T_W_C.topLeftCorner<3, 3>().transpose();
  const Eigen::Matrix3d R = R_C_W * T_W_T.topLeftCorner<3, 3>();
  const Eigen::Vector3d t = R_C_W * (T_W_T.topRightCorner<3, 1>() - T_W_C.topRightCorner<3, 1>());
  Eigen::Matrix4d T;
  T << R(0, 0), R(0, 1), R(0, 2), t(0), R(1, 0), R(1, 1), R(1, 2), t(1), R(2, 0), R(2, 1), R(2, 2), t(2), 0.0,
      0.0, 0.0, 1.0;
  return T;
}

}  // namespace

std::vector<ImageRef> sim_image_refs(const SimConfig& config) {
  std::vector<ImageRef> refs;
  for (const int64_t t_ns : sim_camera_stamps_ns(config)) {
    ImageRef ref;
    ref.t_ns = t_ns;
    ref.filename = std::to_string(t_ns) + ".png";
    refs.push_back(std::move(ref));
  }
  return refs;
}

void write_sim_images(const SimOutput& out, const std::string& out_dir) {
  const SimConfig& c = out.config;
  const std::vector<ImageRef>& images = out.dataset.cameras.at(0).images;
  const std::shared_ptr<const CameraModel> camera = sim_true_camera(c);
  const Trajectory trajectory = sim_trajectory(c);
  RenderOptions options;
  options.blur_sigma_px = c.image_blur_px;
  options.noise_sigma = c.noise_free ? 0.0 : c.image_noise;
  options.vignetting = c.image_vignetting;
  const TargetRenderer renderer(camera, c.target, options);
  const std::string folder = out_dir + "/mav0/cam0/data/";
  make_directories(folder);

  auto T_cam_target = [&](double t) { return cam_from_target(trajectory.T_W_C(t), out.T_W_T); };
  auto render_frame = [&](size_t i) {
    const double t_mid = sim_time_s(images[i].t_ns) + c.timeshift_cam_imu;  // IMU clock
    // Each frame's noise from its own seed: the image does not depend on which thread renders it.
    const uint64_t seed = c.seed ^ (0x9E3779B97F4A7C15ULL * (i + 1));
    cv::Mat image;
    if (c.line_delay == 0.0) {
      image = renderer.render(T_cam_target(t_mid), seed);
    } else {
      std::vector<Eigen::Matrix4d> rows(static_cast<size_t>(camera->height()));
      for (int v = 0; v < camera->height(); ++v) {
        rows[static_cast<size_t>(v)] = T_cam_target(t_mid + (v - 0.5 * camera->height()) * c.line_delay);
      }
      image = renderer.render_rows(rows, seed);
    }
    std::vector<uint8_t> png;
    if (!cv::imencode(".png", image, png)) {
      throw Error(VIC_ERROR_IO, folder + images[i].filename + ": cannot encode the image");
    }
    write_file_atomic(folder + images[i].filename, std::string(png.begin(), png.end()));
  };

  std::atomic<size_t> next{0};
  std::atomic<bool> failed{false};
  std::vector<std::exception_ptr> errors(images.size());
  auto work = [&]() {
    for (size_t i = next++; i < images.size() && !failed; i = next++) {
      try {
        render_frame(i);
      } catch (...) {
        errors[i] = std::current_exception();
        failed = true;
      }
    }
  };
  const size_t threads = std::min<size_t>(std::max(1u, std::thread::hardware_concurrency()), images.size());
  std::vector<std::thread> pool;
  for (size_t t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

}  // namespace vic
