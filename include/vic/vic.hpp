// vic.hpp - a header-only C++17 wrapper over the C ABI of vic.h (and nothing else).
//
// Each handle owns one C handle through a std::unique_ptr whose deleter is the C destroy function, so
// handles are move-only and release what they own. A call that fails throws vic::StatusError, which
// carries the vic_status and the library's one-line message. Arrays of 3-vectors are flat,
// row-major std::vector<double> (n x 3), matrices flat row-major std::array<double, rows * cols>.
// THREAD SAFETY is that of vic.h: one thread per handle at a time, concurrent const calls allowed.
#ifndef VIC_HPP
#define VIC_HPP

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "vic/vic.h"

namespace vic {

// The exception thrown when a call into libvic fails.
class StatusError : public std::runtime_error {
 public:
  StatusError(vic_status status, const std::string& message) : std::runtime_error(message), status_(status) {}
  vic_status status() const noexcept { return status_; }

 private:
  vic_status status_;
};

using Matrix4 = std::array<double, 16>;  // row-major
using Matrix3 = std::array<double, 9>;   // row-major
using Matrix6 = std::array<double, 36>;  // row-major
using Vector3 = std::array<double, 3>;

namespace detail {

// Throws StatusError(status, message) unless status is VIC_OK; an empty message is replaced by the
// status's name. The message must be read after the call returned, so it is never an argument
// evaluated together with the call: handles read theirs in their check(), free calls use check_last.
inline void check(vic_status status, const char* message) {
  if (status == VIC_OK) return;
  throw StatusError(status, message != nullptr && message[0] != '\0' ? message : vic_status_string(status));
}
// For calls without a handle: the thread's message.
inline void check_last(vic_status status) {
  if (status != VIC_OK) check(status, vic_last_errmsg());
}

// NULL for "", so optional paths read naturally from std::string.
inline const char* c_str_or_null(const std::string& text) { return text.empty() ? nullptr : text.c_str(); }

struct DatasetDeleter {
  void operator()(vic_dataset* dataset) const noexcept { vic_dataset_destroy(dataset); }
};
struct ResultDeleter {
  void operator()(vic_result* result) const noexcept { vic_result_destroy(result); }
};
struct CalibratorDeleter {
  void operator()(vic_calibrator* calibrator) const noexcept { vic_calibrator_destroy(calibrator); }
};

}  // namespace detail

// ------------------------------------------------------------------------------------------------
// Names and versions
// ------------------------------------------------------------------------------------------------

inline std::string version_string() { return vic_version_string(); }
inline unsigned version_number() { return vic_version_number(); }
inline std::string status_string(vic_status status) { return vic_status_string(status); }

inline std::string imu_model_name(vic_imu_model model) {
  const char* name = vic_imu_model_name(model);
  if (name == nullptr) throw StatusError(VIC_ERROR_INVALID_ARGUMENT, "unknown IMU model value");
  return name;
}
inline vic_imu_model imu_model_from_name(const std::string& name) {
  vic_imu_model model = VIC_IMU_CALIBRATED;
  detail::check_last(vic_imu_model_from_name(name.c_str(), &model));
  return model;
}
inline std::string backend_name(vic_backend backend) {
  const char* name = vic_backend_name(backend);
  if (name == nullptr) throw StatusError(VIC_ERROR_INVALID_ARGUMENT, "unknown backend value");
  return name;
}
inline vic_backend backend_from_name(const std::string& name) {
  vic_backend backend = VIC_BACKEND_BATCH_ML;
  detail::check_last(vic_backend_from_name(name.c_str(), &backend));
  return backend;
}

// ------------------------------------------------------------------------------------------------
// Dataset
// ------------------------------------------------------------------------------------------------

struct ImuSamples {
  std::vector<int64_t> t_ns;
  std::vector<double> gyro;   // n x 3, rad/s
  std::vector<double> accel;  // n x 3, m/s^2
};

struct FramePoints {
  int64_t t_ns = 0;
  std::vector<int32_t> point_ids;
  std::vector<double> uv;        // n x 2, px
  std::vector<double> p_target;  // n x 3, m
};

struct CameraInfo {
  std::string name;
  vic_camera_model model = VIC_CAMERA_PINHOLE;
  std::vector<double> params;
  int width = 0;
  int height = 0;
};

struct TargetInfo {
  vic_target_type type = VIC_TARGET_APRILGRID;
  int rows = 0;
  int cols = 0;
  double size_or_row_spacing = 0.0;     // AprilGrid tagSize (m) | checkerboard row spacing (m)
  double spacing_or_col_spacing = 0.0;  // AprilGrid tagSpacing (ratio) | checkerboard column spacing (m)
  int border_bits = 0;                  // AprilGrid only
};

struct ImuNoiseInfo {
  double gyroscope_noise_density = 0.0;
  double gyroscope_random_walk = 0.0;
  double accelerometer_noise_density = 0.0;
  double accelerometer_random_walk = 0.0;
  double update_rate = 0.0;
};

// Overrides of a dataset folder's yaml files (Kalibr's --cam, --imu, --target); "" keeps the folder's.
struct DatasetFileOverrides {
  std::string camchain;
  std::string imu;
  std::string target;
};

class DatasetHandle {
 public:
  DatasetHandle() = default;  // holds nothing
  explicit DatasetHandle(vic_dataset* owned) noexcept : handle_(owned) {}

  static DatasetHandle create() {
    vic_dataset* dataset = nullptr;
    detail::check_last(vic_dataset_create(&dataset));
    return DatasetHandle(dataset);
  }
  static DatasetHandle load(const std::string& folder, const DatasetFileOverrides& overrides = {}) {
    vic_dataset* dataset = nullptr;
    detail::check_last(vic_dataset_load(folder.c_str(), detail::c_str_or_null(overrides.camchain),
                                   detail::c_str_or_null(overrides.imu), detail::c_str_or_null(overrides.target),
                                   &dataset));
    return DatasetHandle(dataset);
  }

  vic_dataset* get() const noexcept { return handle_.get(); }
  vic_dataset* release() noexcept { return handle_.release(); }
  explicit operator bool() const noexcept { return static_cast<bool>(handle_); }

  void write(const std::string& folder) const { check(vic_dataset_write(get(), folder.c_str())); }

  // t_ns[n], gyro and accel n x 3.
  void add_imu(const std::vector<int64_t>& t_ns, const std::vector<double>& gyro, const std::vector<double>& accel) {
    if (gyro.size() != 3 * t_ns.size() || accel.size() != 3 * t_ns.size()) {
      throw StatusError(VIC_ERROR_INVALID_ARGUMENT, "add_imu: gyro and accel need 3 values per stamp");
    }
    check(vic_dataset_add_imu(get(), t_ns.size(), t_ns.data(), gyro.data(), accel.data()));
  }
  void set_camera(size_t camera, const std::string& name, vic_camera_model model, const std::vector<double>& params,
                  int width, int height) {
    check(vic_dataset_set_camera(get(), camera, detail::c_str_or_null(name), model, params.data(), params.size(),
                                 width, height));
  }
  // point_ids[n], uv n x 2, p_target n x 3.
  void add_frame(size_t camera, int64_t t_ns, const std::vector<int32_t>& point_ids, const std::vector<double>& uv,
                 const std::vector<double>& p_target) {
    if (uv.size() != 2 * point_ids.size() || p_target.size() != 3 * point_ids.size()) {
      throw StatusError(VIC_ERROR_INVALID_ARGUMENT, "add_frame: uv needs 2 and p_target 3 values per point id");
    }
    check(vic_dataset_add_frame(get(), camera, t_ns, point_ids.size(), point_ids.data(), uv.data(),
                                p_target.data()));
  }
  void set_target_aprilgrid(int tag_rows, int tag_cols, double tag_size, double tag_spacing, int border_bits = 2) {
    check(vic_dataset_set_target_aprilgrid(get(), tag_rows, tag_cols, tag_size, tag_spacing, border_bits));
  }
  void set_target_checkerboard(int rows, int cols, double row_spacing, double col_spacing) {
    check(vic_dataset_set_target_checkerboard(get(), rows, cols, row_spacing, col_spacing));
  }
  void set_imu_noise(const ImuNoiseInfo& noise) {
    check(vic_dataset_set_imu_noise(get(), noise.gyroscope_noise_density, noise.gyroscope_random_walk,
                                    noise.accelerometer_noise_density, noise.accelerometer_random_walk,
                                    noise.update_rate));
  }

  size_t imu_count() const { return vic_dataset_imu_count(get()); }
  size_t camera_count() const { return vic_dataset_camera_count(get()); }
  size_t frame_count(size_t camera) const { return vic_dataset_frame_count(get(), camera); }
  size_t corner_count(size_t camera) const { return vic_dataset_corner_count(get(), camera); }

  ImuSamples imu(size_t first, size_t n) const {
    ImuSamples samples;
    samples.t_ns.resize(n);
    samples.gyro.resize(3 * n);
    samples.accel.resize(3 * n);
    check(vic_dataset_get_imu(get(), first, n, samples.t_ns.data(), samples.gyro.data(), samples.accel.data()));
    return samples;
  }
  ImuSamples imu() const { return imu(0, imu_count()); }

  FramePoints frame(size_t camera, size_t frame) const {
    FramePoints points;
    size_t n = 0;
    check(vic_dataset_get_frame(get(), camera, frame, &points.t_ns, &n));
    points.point_ids.resize(n);
    points.uv.resize(2 * n);
    points.p_target.resize(3 * n);
    check(vic_dataset_get_frame_points(get(), camera, frame, points.point_ids.data(), points.uv.data(),
                                       points.p_target.data()));
    return points;
  }

  CameraInfo camera(size_t camera) const {
    CameraInfo info;
    const char* name = nullptr;
    size_t n_params = 0;
    check(vic_dataset_get_camera(get(), camera, &name, &info.model, nullptr, &n_params, &info.width, &info.height));
    info.name = name;
    info.params.resize(n_params);
    check(vic_dataset_get_camera(get(), camera, nullptr, nullptr, info.params.data(), &n_params, nullptr, nullptr));
    return info;
  }

  TargetInfo target() const {
    TargetInfo info;
    check(vic_dataset_get_target(get(), &info.type, &info.rows, &info.cols, &info.size_or_row_spacing,
                                 &info.spacing_or_col_spacing, &info.border_bits));
    return info;
  }

  ImuNoiseInfo imu_noise() const {
    ImuNoiseInfo noise;
    check(vic_dataset_get_imu_noise(get(), &noise.gyroscope_noise_density, &noise.gyroscope_random_walk,
                                    &noise.accelerometer_noise_density, &noise.accelerometer_random_walk,
                                    &noise.update_rate));
    return noise;
  }

 private:
  void check(vic_status status) const {
    detail::check(status, get() != nullptr ? vic_dataset_errmsg(get()) : vic_last_errmsg());
  }
  std::unique_ptr<vic_dataset, detail::DatasetDeleter> handle_;
};

// ------------------------------------------------------------------------------------------------
// Result
// ------------------------------------------------------------------------------------------------

struct Sigmas {
  Vector3 rotation_rad{};   // of d in R_cam_imu = R^_cam_imu Exp(d)
  Vector3 translation_m{};  // of p_imu_cam
  double timeshift_s = 0.0;
};

class ResultHandle {
 public:
  ResultHandle() = default;  // holds nothing
  explicit ResultHandle(vic_result* owned) noexcept : handle_(owned) {}

  vic_result* get() const noexcept { return handle_.get(); }
  vic_result* release() noexcept { return handle_.release(); }
  explicit operator bool() const noexcept { return static_cast<bool>(handle_); }

  std::string backend() const { return checked(vic_result_backend(get())); }
  std::string imu_model() const { return checked(vic_result_imu_model(get())); }
  bool converged() const { return vic_result_converged(get()) != 0; }
  int iterations() const { return vic_result_iterations(get()); }
  double runtime_s() const { return vic_result_runtime_s(get()); }
  size_t camera_count() const { return vic_result_camera_count(get()); }

  Matrix4 T_cam_imu(size_t camera) const {
    Matrix4 T{};
    check(vic_result_T_cam_imu(get(), camera, T.data()));
    return T;
  }
  double timeshift_cam_imu(size_t camera) const {
    double timeshift = 0.0;
    check(vic_result_timeshift(get(), camera, &timeshift));
    return timeshift;
  }
  std::optional<double> line_delay(size_t camera) const {
    int has_value = 0;
    double line_delay = 0.0;
    check(vic_result_line_delay(get(), camera, &has_value, &line_delay));
    return has_value != 0 ? std::optional<double>(line_delay) : std::nullopt;
  }
  Sigmas sigmas(size_t camera) const {
    Sigmas sigmas;
    check(vic_result_sigmas(get(), camera, sigmas.rotation_rad.data(), sigmas.translation_m.data(),
                            &sigmas.timeshift_s));
    return sigmas;
  }
  Matrix6 extrinsic_covariance(size_t camera) const {
    Matrix6 cov{};
    check(vic_result_extrinsic_covariance(get(), camera, cov.data()));
    return cov;
  }
  Matrix3 imu_matrix(vic_imu_matrix which) const {
    Matrix3 matrix{};
    check(vic_result_imu_matrix(get(), which, matrix.data()));
    return matrix;
  }
  Vector3 vector3(vic_result_vector which) const {
    Vector3 vector{};
    check(vic_result_vector3(get(), which, vector.data()));
    return vector;
  }
  double reprojection_rms_px() const {
    double rms = 0.0;
    check(vic_result_residuals(get(), &rms, nullptr));
    return rms;
  }
  double normalized_cost() const {
    double cost = 0.0;
    check(vic_result_residuals(get(), nullptr, &cost));
    return cost;
  }

  // The result object of `vic calibrate --json`.
  std::string json() const { return checked(vic_result_json(get())); }
  void write_json(const std::string& path) const { check(vic_result_write_json(get(), path.c_str())); }
  void write_yaml(const std::string& path) const { check(vic_result_write_yaml(get(), path.c_str())); }

 private:
  const char* message() const { return get() != nullptr ? vic_result_errmsg(get()) : vic_last_errmsg(); }
  void check(vic_status status) const { detail::check(status, message()); }
  // A string getter's value. NULL means an empty handle (VIC_ERROR_INVALID_ARGUMENT) or, from
  // vic_result_json only, a failure to build the JSON, which the C ABI reports without a status
  // (VIC_ERROR_INTERNAL here; the message tells).
  std::string checked(const char* text) const {
    if (text == nullptr) {
      throw StatusError(get() == nullptr ? VIC_ERROR_INVALID_ARGUMENT : VIC_ERROR_INTERNAL, message());
    }
    return text;
  }
  std::unique_ptr<vic_result, detail::ResultDeleter> handle_;
};

// ------------------------------------------------------------------------------------------------
// Simulator
// ------------------------------------------------------------------------------------------------

struct Simulation {
  DatasetHandle dataset;
  ResultHandle truth;  // backend "truth"
};

// Simulates from a YAML configuration (std::nullopt: the defaults). config_name names it in messages
// (e.g. its path); out_dir, when not "", receives the dataset folder and truth.yaml.
inline Simulation simulate(const std::optional<std::string>& config_yaml = std::nullopt,
                           const std::string& config_name = "", const std::string& out_dir = "") {
  vic_dataset* dataset = nullptr;
  vic_result* truth = nullptr;
  detail::check_last(vic_simulate(config_yaml ? config_yaml->c_str() : nullptr, detail::c_str_or_null(config_name),
                             detail::c_str_or_null(out_dir), &dataset, &truth));
  return Simulation{DatasetHandle(dataset), ResultHandle(truth)};
}

// ------------------------------------------------------------------------------------------------
// Calibration
// ------------------------------------------------------------------------------------------------

class CalibratorHandle {
 public:
  CalibratorHandle() = default;  // holds nothing
  explicit CalibratorHandle(vic_calibrator* owned) noexcept : handle_(owned) {}

  static CalibratorHandle create(vic_backend backend) {
    vic_calibrator* calibrator = nullptr;
    detail::check_last(vic_calibrator_create(backend, &calibrator));
    return CalibratorHandle(calibrator);
  }

  vic_calibrator* get() const noexcept { return handle_.get(); }
  vic_calibrator* release() noexcept { return handle_.release(); }
  explicit operator bool() const noexcept { return static_cast<bool>(handle_); }

  void set_int(vic_option option, int64_t value) { check(vic_calibrator_set_int(get(), option, value)); }
  void set_double(vic_option option, double value) { check(vic_calibrator_set_double(get(), option, value)); }
  int64_t get_int(vic_option option) const {
    int64_t value = 0;
    check(vic_calibrator_get_int(get(), option, &value));
    return value;
  }

  void set_imu_model(vic_imu_model model) { set_int(VIC_OPT_IMU_MODEL, model); }
  void set_estimate_timeshift(bool estimate) { set_int(VIC_OPT_ESTIMATE_TIMESHIFT, estimate ? 1 : 0); }
  void set_max_iterations(int iterations) { set_int(VIC_OPT_MAX_ITERATIONS, iterations); }
  void set_verbose(bool verbose) { set_int(VIC_OPT_VERBOSE, verbose ? 1 : 0); }

  ResultHandle run(const DatasetHandle& dataset) {
    vic_result* result = nullptr;
    check(vic_calibrator_run(get(), dataset.get(), &result));
    return ResultHandle(result);
  }

 private:
  void check(vic_status status) const {
    detail::check(status, get() != nullptr ? vic_calibrator_errmsg(get()) : vic_last_errmsg());
  }
  std::unique_ptr<vic_calibrator, detail::CalibratorDeleter> handle_;
};

}  // namespace vic

#endif  // VIC_HPP
