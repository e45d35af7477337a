// vic_dataset: building a dataset in memory and reading it back (vic.h "Dataset").
#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "capi/handles.hpp"

using vic::capi::guard;
using vic::capi::in_context;
using vic::capi::require_index;
using vic::capi::require_non_null;
using vic::capi::slot_of;
using vic::capi::throw_invalid_argument;

namespace {

bool all_finite(const double* values, size_t n) {
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(values[i])) return false;
  }
  return true;
}

[[noreturn]] void throw_bad_value(const char* function, const std::string& reason) {
  throw vic::Error(VIC_ERROR_BAD_INPUT, std::string(function) + ": " + reason);
}

void require_finite(const char* function, double value, const char* name) {
  if (!std::isfinite(value)) throw_bad_value(function, std::string(name) + " is not finite");
}

vic::Dataset& dataset_of(const char* function, vic_dataset* dataset) {
  require_non_null(function, dataset, "dataset");
  return dataset->dataset;
}

const vic::Dataset& dataset_of(const char* function, const vic_dataset* dataset) {
  require_non_null(function, dataset, "dataset");
  return dataset->dataset;
}

const vic::CameraStream& camera_of(const char* function, const vic::Dataset& dataset, size_t camera) {
  require_index(function, camera, dataset.cameras.size(), "camera");
  return dataset.cameras[camera];
}

const vic::Frame& frame_of(const char* function, const vic::Dataset& dataset, size_t camera,
                           size_t frame) {
  const vic::CameraStream& stream = camera_of(function, dataset, camera);
  require_index(function, frame, stream.frames.size(), "frame");
  return stream.frames[frame];
}

}  // namespace

extern "C" {

vic_status vic_dataset_create(vic_dataset** dataset) {
  return guard(nullptr, __func__, [&](const char* fn) {
    require_non_null(fn, dataset, "dataset");
    *dataset = nullptr;
    *dataset = new vic_dataset();
  });
}

void vic_dataset_destroy(vic_dataset* dataset) { delete dataset; }

const char* vic_dataset_errmsg(const vic_dataset* dataset) {
  return dataset == nullptr ? "vic_dataset_errmsg: dataset is NULL" : dataset->error.get();
}

vic_status vic_dataset_add_imu(vic_dataset* dataset, size_t n, const int64_t* t_ns, const double* gyro,
                               const double* accel) {
  return guard(slot_of(dataset), __func__, [&](const char* fn) {
    vic::Dataset& data = dataset_of(fn, dataset);
    if (n == 0) return;
    require_non_null(fn, t_ns, "t_ns");
    require_non_null(fn, gyro, "gyro");
    require_non_null(fn, accel, "accel");
    // Validate everything before appending anything, so a failed call leaves the dataset unchanged.
    int64_t t_previous = data.imu.empty() ? 0 : data.imu.back().t_ns;
    for (size_t i = 0; i < n; ++i) {
      if ((i > 0 || !data.imu.empty()) && t_ns[i] <= t_previous) {
        throw_bad_value(fn, "sample " + std::to_string(i) + ": stamp " + std::to_string(t_ns[i]) +
                                      " ns is not after the previous sample's " +
                                      std::to_string(t_previous) + " ns");
      }
      if (!all_finite(gyro + 3 * i, 3) || !all_finite(accel + 3 * i, 3)) {
        throw_bad_value(fn, "sample " + std::to_string(i) + ": a gyro or accel value is not finite");
      }
      t_previous = t_ns[i];
    }
    data.imu.reserve(data.imu.size() + n);
    for (size_t i = 0; i < n; ++i) {
      vic::ImuSample sample;
      sample.t_ns = t_ns[i];
      sample.gyro = Eigen::Vector3d(gyro[3 * i], gyro[3 * i + 1], gyro[3 * i + 2]);
      sample.accel = Eigen::Vector3d(accel[3 * i], accel[3 * i + 1], accel[3 * i + 2]);
      data.imu.push_back(sample);
    }
  });
}

vic_status vic_dataset_set_camera(vic_dataset* dataset, size_t camera, const char* name,
                                  vic_camera_model model, const double* params, size_t n_params,
                                  int width, int height) {
  return guard(slot_of(dataset), __func__, [&](const char* fn) {
    vic::Dataset& data = dataset_of(fn, dataset);
    if (camera > data.cameras.size()) {
      throw_invalid_argument(fn, "camera " + std::to_string(camera) +
                                           " is out of range (cameras are added in order; count " +
                                           std::to_string(data.cameras.size()) + ")");
    }
    if (model < VIC_CAMERA_PINHOLE || model > VIC_CAMERA_SCARAMUZZA) {
      throw_invalid_argument(fn, "unknown camera model " + std::to_string(static_cast<int>(model)));
    }
    if (n_params > 0) require_non_null(fn, params, "params");
    if (name != nullptr && name[0] == '\0') throw_invalid_argument(fn, "name is empty");
    if (!all_finite(params, n_params)) throw_bad_value(fn, "a camera parameter is not finite");
    std::shared_ptr<const vic::CameraModel> camera_model =
        in_context(std::string(fn) + ": camera " + std::to_string(camera), [&] {
          return vic::make_camera(model, std::vector<double>(params, params + n_params), width, height);
        });
    const std::string camera_name = name != nullptr ? name : "cam" + std::to_string(camera);
    if (camera == data.cameras.size()) data.cameras.emplace_back();
    data.cameras[camera].name = camera_name;
    data.cameras[camera].model = std::move(camera_model);
  });
}

vic_status vic_dataset_add_frame(vic_dataset* dataset, size_t camera, int64_t t_ns, size_t n,
                                 const int32_t* point_ids, const double* uv, const double* p_target) {
  return guard(slot_of(dataset), __func__, [&](const char* fn) {
    vic::Dataset& data = dataset_of(fn, dataset);
    require_index(fn, camera, data.cameras.size(), "camera");
    vic::CameraStream& stream = data.cameras[camera];
    if (n == 0) throw_invalid_argument(fn, "a frame needs at least one correspondence");
    require_non_null(fn, point_ids, "point_ids");
    require_non_null(fn, uv, "uv");
    require_non_null(fn, p_target, "p_target");
    if (!stream.frames.empty() && t_ns <= stream.frames.back().t_ns) {
      throw_bad_value(fn, "frame stamp " + std::to_string(t_ns) + " ns is not after the previous frame's " +
                                    std::to_string(stream.frames.back().t_ns) + " ns");
    }
    vic::Frame frame;
    frame.t_ns = t_ns;
    frame.observations.resize(n);
    for (size_t i = 0; i < n; ++i) {
      if (!all_finite(uv + 2 * i, 2) || !all_finite(p_target + 3 * i, 3)) {
        throw_bad_value(fn, "correspondence " + std::to_string(i) + ": a coordinate is not finite");
      }
      vic::Observation& observation = frame.observations[i];
      observation.point_id = point_ids[i];
      observation.uv = Eigen::Vector2d(uv[2 * i], uv[2 * i + 1]);
      observation.p_T = Eigen::Vector3d(p_target[3 * i], p_target[3 * i + 1], p_target[3 * i + 2]);
    }
    std::vector<int32_t> ids(point_ids, point_ids + n);
    std::sort(ids.begin(), ids.end());
    const auto duplicate = std::adjacent_find(ids.begin(), ids.end());
    if (duplicate != ids.end()) {
      throw_bad_value(fn, "point id " + std::to_string(*duplicate) + " appears twice in the frame");
    }
    stream.frames.push_back(std::move(frame));
  });
}

vic_status vic_dataset_set_target_aprilgrid(vic_dataset* dataset, int tag_rows, int tag_cols,
                                            double tag_size, double tag_spacing, int border_bits) {
  return guard(slot_of(dataset), __func__, [&](const char* fn) {
    vic::Dataset& data = dataset_of(fn, dataset);
    require_finite(fn, tag_size, "tag_size");
    require_finite(fn, tag_spacing, "tag_spacing");
    const vic::Target target = vic::Target::aprilgrid(tag_rows, tag_cols, tag_size, tag_spacing, border_bits);
    in_context(fn, [&] { target.validate(); });
    data.target = target;
    data.has_target = true;
  });
}

vic_status vic_dataset_set_target_checkerboard(vic_dataset* dataset, int rows, int cols, double row_spacing,
                                               double col_spacing) {
  return guard(slot_of(dataset), __func__, [&](const char* fn) {
    vic::Dataset& data = dataset_of(fn, dataset);
    require_finite(fn, row_spacing, "row_spacing");
    require_finite(fn, col_spacing, "col_spacing");
    const vic::Target target = vic::Target::checkerboard(rows, cols, row_spacing, col_spacing);
    in_context(fn, [&] { target.validate(); });
    data.target = target;
    data.has_target = true;
  });
}

vic_status vic_dataset_set_imu_noise(vic_dataset* dataset, double gyroscope_noise_density,
                                     double gyroscope_random_walk, double accelerometer_noise_density,
                                     double accelerometer_random_walk, double update_rate) {
  return guard(slot_of(dataset), __func__, [&](const char* fn) {
    vic::Dataset& data = dataset_of(fn, dataset);
    const std::pair<const char*, double> densities[] = {
        {"gyroscope_noise_density", gyroscope_noise_density},
        {"gyroscope_random_walk", gyroscope_random_walk},
        {"accelerometer_noise_density", accelerometer_noise_density},
        {"accelerometer_random_walk", accelerometer_random_walk}};
    for (const auto& [name, value] : densities) {
      require_finite(fn, value, name);
      if (value < 0.0) throw_bad_value(fn, std::string(name) + " is negative");
    }
    require_finite(fn, update_rate, "update_rate");
    if (update_rate <= 0.0) throw_bad_value(fn, "update_rate must be positive");
    data.imu_noise.gyroscope_noise_density = gyroscope_noise_density;
    data.imu_noise.gyroscope_random_walk = gyroscope_random_walk;
    data.imu_noise.accelerometer_noise_density = accelerometer_noise_density;
    data.imu_noise.accelerometer_random_walk = accelerometer_random_walk;
    data.imu_noise.update_rate = update_rate;
    data.has_imu_noise = true;
  });
}

size_t vic_dataset_imu_count(const vic_dataset* dataset) {
  size_t count = 0;
  (void)guard(slot_of(dataset), __func__, [&](const char* fn) { count = dataset_of(fn, dataset).imu.size(); });
  return count;
}

size_t vic_dataset_camera_count(const vic_dataset* dataset) {
  size_t count = 0;
  (void)guard(slot_of(dataset), __func__, [&](const char* fn) { count = dataset_of(fn, dataset).cameras.size(); });
  return count;
}

size_t vic_dataset_frame_count(const vic_dataset* dataset, size_t camera) {
  size_t count = 0;
  (void)guard(slot_of(dataset), __func__, [&](const char* fn) {
    count = camera_of(fn, dataset_of(fn, dataset), camera).frames.size();
  });
  return count;
}

size_t vic_dataset_corner_count(const vic_dataset* dataset, size_t camera) {
  size_t count = 0;
  (void)guard(slot_of(dataset), __func__, [&](const char* fn) {
    for (const vic::Frame& frame : camera_of(fn, dataset_of(fn, dataset), camera).frames) {
      count += frame.observations.size();
    }
  });
  return count;
}

vic_status vic_dataset_get_imu(const vic_dataset* dataset, size_t first, size_t n, int64_t* t_ns,
                               double* gyro, double* accel) {
  return guard(slot_of(dataset), __func__, [&](const char* fn) {
    const vic::Dataset& data = dataset_of(fn, dataset);
    if (first > data.imu.size() || n > data.imu.size() - first) {
      throw_invalid_argument(fn, "samples [" + std::to_string(first) + ", " + std::to_string(first) +
                                           " + " + std::to_string(n) + ") are out of range (count " +
                                           std::to_string(data.imu.size()) + ")");
    }
    for (size_t i = 0; i < n; ++i) {
      const vic::ImuSample& sample = data.imu[first + i];
      if (t_ns != nullptr) t_ns[i] = sample.t_ns;
      for (int k = 0; k < 3; ++k) {
        if (gyro != nullptr) gyro[3 * i + k] = sample.gyro[k];
        if (accel != nullptr) accel[3 * i + k] = sample.accel[k];
      }
    }
  });
}

vic_status vic_dataset_get_frame(const vic_dataset* dataset, size_t camera, size_t frame, int64_t* t_ns,
                                 size_t* n_points) {
  return guard(slot_of(dataset), __func__, [&](const char* fn) {
    const vic::Frame& f = frame_of(fn, dataset_of(fn, dataset), camera, frame);
    if (t_ns != nullptr) *t_ns = f.t_ns;
    if (n_points != nullptr) *n_points = f.observations.size();
  });
}

vic_status vic_dataset_get_frame_points(const vic_dataset* dataset, size_t camera, size_t frame,
                                        int32_t* point_ids, double* uv, double* p_target) {
  return guard(slot_of(dataset), __func__, [&](const char* fn) {
    const vic::Frame& f = frame_of(fn, dataset_of(fn, dataset), camera, frame);
    for (size_t i = 0; i < f.observations.size(); ++i) {
      const vic::Observation& observation = f.observations[i];
      if (point_ids != nullptr) point_ids[i] = observation.point_id;
      for (int k = 0; k < 2; ++k) {
        if (uv != nullptr) uv[2 * i + k] = observation.uv[k];
      }
      for (int k = 0; k < 3; ++k) {
        if (p_target != nullptr) p_target[3 * i + k] = observation.p_T[k];
      }
    }
  });
}

vic_status vic_dataset_get_camera(const vic_dataset* dataset, size_t camera, const char** name,
                                  vic_camera_model* model, double* params, size_t* n_params, int* width,
                                  int* height) {
  return guard(slot_of(dataset), __func__, [&](const char* fn) {
    const vic::CameraStream& stream = camera_of(fn, dataset_of(fn, dataset), camera);
    if (params != nullptr) require_non_null(fn, n_params, "n_params (the capacity of params)");
    if (!stream.model) throw vic::Error(VIC_ERROR_INTERNAL, std::string(fn) + ": camera has no model");
    const Eigen::VectorXd& values = stream.model->params();
    const size_t count = static_cast<size_t>(values.size());
    if (params != nullptr && *n_params < count) {
      const size_t capacity = *n_params;
      *n_params = count;
      throw_invalid_argument(fn, "params holds " + std::to_string(capacity) + " values, the camera has " +
                                           std::to_string(count));
    }
    if (params != nullptr) std::copy(values.data(), values.data() + count, params);
    if (n_params != nullptr) *n_params = count;
    if (name != nullptr) *name = stream.name.c_str();
    if (model != nullptr) *model = stream.model->type();
    if (width != nullptr) *width = stream.model->width();
    if (height != nullptr) *height = stream.model->height();
  });
}

vic_status vic_dataset_get_target(const vic_dataset* dataset, vic_target_type* type, int* rows, int* cols,
                                  double* size_or_row_spacing, double* spacing_or_col_spacing,
                                  int* border_bits) {
  return guard(slot_of(dataset), __func__, [&](const char* fn) {
    const vic::Dataset& data = dataset_of(fn, dataset);
    if (!data.has_target) throw_invalid_argument(fn, "the dataset has no target");
    const vic::Target& target = data.target;
    const bool aprilgrid = target.type == VIC_TARGET_APRILGRID;
    if (type != nullptr) *type = target.type;
    if (rows != nullptr) *rows = target.rows;
    if (cols != nullptr) *cols = target.cols;
    if (size_or_row_spacing != nullptr) *size_or_row_spacing = aprilgrid ? target.tag_size : target.row_spacing;
    if (spacing_or_col_spacing != nullptr) {
      *spacing_or_col_spacing = aprilgrid ? target.tag_spacing : target.col_spacing;
    }
    if (border_bits != nullptr) *border_bits = aprilgrid ? target.border_bits : 0;
  });
}

vic_status vic_dataset_get_imu_noise(const vic_dataset* dataset, double* gyroscope_noise_density,
                                     double* gyroscope_random_walk, double* accelerometer_noise_density,
                                     double* accelerometer_random_walk, double* update_rate) {
  return guard(slot_of(dataset), __func__, [&](const char* fn) {
    const vic::Dataset& data = dataset_of(fn, dataset);
    if (!data.has_imu_noise) throw_invalid_argument(fn, "the dataset has no IMU noise model");
    const vic::ImuNoise& noise = data.imu_noise;
    if (gyroscope_noise_density != nullptr) *gyroscope_noise_density = noise.gyroscope_noise_density;
    if (gyroscope_random_walk != nullptr) *gyroscope_random_walk = noise.gyroscope_random_walk;
    if (accelerometer_noise_density != nullptr) *accelerometer_noise_density = noise.accelerometer_noise_density;
    if (accelerometer_random_walk != nullptr) *accelerometer_random_walk = noise.accelerometer_random_walk;
    if (update_rate != nullptr) *update_rate = noise.update_rate;
  });
}

}  // extern "C"
