// IMU noise identification of vic.h (lib/estimate/noise_identification): the vic_noise_result
// handle, its getters, JSON and imu.yaml.
#include <algorithm>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>
#include <system_error>
#include <utility>

#include "capi/handles.hpp"
#include "estimate/noise_identification.hpp"
#include "estimate/noise_report.hpp"
#include "io/euroc.hpp"
#include "io/imu_yaml.hpp"

struct vic_noise_result {
  explicit vic_noise_result(vic::NoiseIdentification r) : result(std::move(r)) {}
  vic::NoiseIdentification result;
  vic::capi::ErrorSlot error;
  vic::capi::LazyText json;  // vic_noise_result_json
  vic::capi::LazyText yaml;  // the imu.yaml text
};

using vic::capi::guard;
using vic::capi::require_index;
using vic::capi::require_non_null;
using vic::capi::set_optional;
using vic::capi::slot_of;
using vic::capi::throw_invalid_argument;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const vic::NoiseTriadEstimate& triad_of(const char* fn, const vic_noise_result* result,
                                        vic_noise_sensor sensor) {
  switch (sensor) {
    case VIC_NOISE_GYROSCOPE: return result->result.gyro;
    case VIC_NOISE_ACCELEROMETER: return result->result.accel;
  }
  throw_invalid_argument(fn, "unknown sensor " + std::to_string(static_cast<int>(sensor)));
}

const vic::NoiseAxisEstimate& axis_of(const char* fn, const vic_noise_result* result,
                                      vic_noise_sensor sensor, int axis) {
  const vic::NoiseTriadEstimate& triad = triad_of(fn, result, sensor);
  if (axis < 0 || axis > 2) throw_invalid_argument(fn, "axis " + std::to_string(axis) + " is not 0, 1 or 2");
  return triad.axes[static_cast<size_t>(axis)];
}

void identify(const std::vector<vic::ImuSample>& imu, const std::string& source,
              vic_noise_result** result) {
  *result = std::make_unique<vic_noise_result>(vic::identify_imu_noise(imu, source)).release();
}

const std::string& yaml_of(const vic_noise_result* result) {
  return result->yaml.get([&] {
    return vic::imu_yaml_with_comments(result->result.kalibr, vic::noise_identification_yaml_comments(result->result));
  });
}

void copy(double* out, const std::vector<double>& values) {
  if (out != nullptr) std::copy(values.begin(), values.end(), out);
}

}  // namespace

extern "C" {

vic_status vic_noise_identify(const vic_dataset* dataset, vic_noise_result** result) {
  return guard(nullptr, __func__, [&](const char* fn) {
    require_non_null(fn, result, "result");
    *result = nullptr;
    require_non_null(fn, dataset, "dataset");
    const vic::Dataset& d = dataset->dataset;
    identify(d.imu, d.root.empty() ? std::string(fn) : d.root + "/mav0/imu0/data.csv", result);
  });
}

vic_status vic_noise_identify_path(const char* path, vic_noise_result** result) {
  return guard(nullptr, __func__, [&](const char* fn) {
    require_non_null(fn, result, "result");
    *result = nullptr;
    require_non_null(fn, path, "path");
    if (path[0] == '\0') throw_invalid_argument(fn, "path is empty");
    std::string csv = path;
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) {
      csv = (std::filesystem::path(path) / "mav0" / "imu0" / "data.csv").string();
      if (!std::filesystem::is_regular_file(csv, ec)) {
        vic::throw_bad_input(path, 0, "not a dataset folder: mav0/imu0/data.csv is missing");
      }
    }
    identify(vic::load_imu_csv(csv), csv, result);
  });
}

void vic_noise_result_destroy(vic_noise_result* result) { delete result; }

const char* vic_noise_result_errmsg(const vic_noise_result* result) {
  return result == nullptr ? "vic_noise_result_errmsg: result is NULL" : result->error.get();
}

vic_status vic_noise_result_kalibr(const vic_noise_result* result, double* gyroscope_noise_density,
                                   double* gyroscope_random_walk, double* accelerometer_noise_density,
                                   double* accelerometer_random_walk, double* update_rate) {
  return guard(slot_of(result), __func__, [&](const char* fn) {
    require_non_null(fn, result, "result");
    const vic::ImuNoise& k = result->result.kalibr;
    set_optional(gyroscope_noise_density, k.gyroscope_noise_density);
    set_optional(gyroscope_random_walk, k.gyroscope_random_walk);
    set_optional(accelerometer_noise_density, k.accelerometer_noise_density);
    set_optional(accelerometer_random_walk, k.accelerometer_random_walk);
    set_optional(update_rate, k.update_rate);
  });
}

vic_status vic_noise_result_axis(const vic_noise_result* result, vic_noise_sensor sensor, int axis,
                                 vic_noise_parameter parameter, double* value, double* ci95_low,
                                 double* ci95_high) {
  return guard(slot_of(result), __func__, [&](const char* fn) {
    require_non_null(fn, result, "result");
    require_non_null(fn, value, "value");
    const vic::NoiseAxisEstimate& a = axis_of(fn, result, sensor, axis);
    double v = 0.0, low = kNaN, high = kNaN;
    switch (parameter) {
      case VIC_NOISE_DENSITY:
        v = a.noise_density;
        low = a.noise_density_ci95[0];
        high = a.noise_density_ci95[1];
        break;
      case VIC_NOISE_RANDOM_WALK:
        v = a.random_walk;
        low = a.random_walk_ci95[0];
        high = a.random_walk_ci95[1];
        break;
      case VIC_NOISE_BIAS_INSTABILITY: v = a.allan.B; break;
      case VIC_NOISE_RATE_RAMP: v = a.allan.R; break;
      case VIC_NOISE_ALLAN_DENSITY: v = a.allan.N; break;
      case VIC_NOISE_ALLAN_RANDOM_WALK: v = a.allan.K; break;
      default:
        throw_invalid_argument(fn, "unknown parameter " + std::to_string(static_cast<int>(parameter)));
    }
    *value = v;
    set_optional(ci95_low, low);
    set_optional(ci95_high, high);
  });
}

vic_status vic_noise_result_worst_axis(const vic_noise_result* result, vic_noise_sensor sensor,
                                       vic_noise_parameter parameter, int* axis) {
  return guard(slot_of(result), __func__, [&](const char* fn) {
    require_non_null(fn, result, "result");
    require_non_null(fn, axis, "axis");
    const vic::NoiseTriadEstimate& t = triad_of(fn, result, sensor);
    if (parameter == VIC_NOISE_DENSITY) {
      *axis = t.worst_noise_density_axis;
    } else if (parameter == VIC_NOISE_RANDOM_WALK) {
      *axis = t.worst_random_walk_axis;
    } else {
      throw_invalid_argument(fn, "a Kalibr key is VIC_NOISE_DENSITY or VIC_NOISE_RANDOM_WALK");
    }
  });
}

size_t vic_noise_result_tau_count(const vic_noise_result* result) {
  size_t count = 0;
  (void)guard(slot_of(result), __func__, [&](const char* fn) {
    require_non_null(fn, result, "result");
    count = result->result.tau_s.size();
  });
  return count;
}

vic_status vic_noise_result_allan(const vic_noise_result* result, vic_noise_sensor sensor, int axis,
                                  double* tau, double* adev, double* adev_ci95_low,
                                  double* adev_ci95_high, double* fit_adev, double* model_adev) {
  return guard(slot_of(result), __func__, [&](const char* fn) {
    require_non_null(fn, result, "result");
    const vic::NoiseAxisEstimate& a = axis_of(fn, result, sensor, axis);
    copy(tau, result->result.tau_s);
    copy(adev, a.adev);
    copy(adev_ci95_low, a.adev_ci95_low);
    copy(adev_ci95_high, a.adev_ci95_high);
    copy(fit_adev, a.fit_adev);
    copy(model_adev, a.model_adev);
  });
}

size_t vic_noise_result_warning_count(const vic_noise_result* result) {
  size_t count = 0;
  (void)guard(slot_of(result), __func__, [&](const char* fn) {
    require_non_null(fn, result, "result");
    count = result->result.warnings.size();
  });
  return count;
}

const char* vic_noise_result_warning(const vic_noise_result* result, size_t index) {
  const char* warning = nullptr;
  (void)guard(slot_of(result), __func__, [&](const char* fn) {
    require_non_null(fn, result, "result");
    require_index(fn, index, result->result.warnings.size(), "warning");
    warning = result->result.warnings[index].c_str();
  });
  return warning;
}

const char* vic_noise_result_json(const vic_noise_result* result) {
  const char* json = nullptr;
  (void)guard(slot_of(result), __func__, [&](const char* fn) {
    require_non_null(fn, result, "result");
    json = result->json
               .get([&] {
                 // A source path that is not UTF-8 is written with replacement characters.
                 return vic::noise_identification_json(result->result)
                     .dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
               })
               .c_str();
  });
  return json;
}

const char* vic_noise_result_imu_yaml(const vic_noise_result* result) {
  const char* yaml = nullptr;
  (void)guard(slot_of(result), __func__, [&](const char* fn) {
    require_non_null(fn, result, "result");
    yaml = yaml_of(result).c_str();
  });
  return yaml;
}

vic_status vic_noise_result_write_imu_yaml(const vic_noise_result* result, const char* path) {
  return guard(slot_of(result), __func__, [&](const char* fn) {
    require_non_null(fn, result, "result");
    require_non_null(fn, path, "path");
    if (path[0] == '\0') throw_invalid_argument(fn, "path is empty");
    vic::write_imu_yaml(path, result->result.kalibr,
                        vic::noise_identification_yaml_comments(result->result));
  });
}

}  // extern "C"
