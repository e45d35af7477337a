// vic_calibrator: a backend and its options; runs the estimator on a dataset (vic.h "Calibration").
#include <limits>
#include <string>

#include "capi/handles.hpp"

using vic::capi::guard;
using vic::capi::require_non_null;
using vic::capi::slot_of;
using vic::capi::throw_invalid_argument;

namespace {

bool valid_backend(vic_backend backend) {
  return backend == VIC_BACKEND_BATCH_ML || backend == VIC_BACKEND_EKF_PEM;
}

void require_range(const char* function, const char* option, int64_t value, int64_t low, int64_t high) {
  if (value < low || value > high) {
    throw_invalid_argument(function, std::string(option) + " = " + std::to_string(value) + " is outside [" +
                                         std::to_string(low) + ", " + std::to_string(high) + "]");
  }
}

}  // namespace

extern "C" {

vic_status vic_calibrator_create(vic_backend backend, vic_calibrator** calibrator) {
  return guard(nullptr, __func__, [&](const char* fn) {
    require_non_null(fn, calibrator, "calibrator");
    *calibrator = nullptr;
    if (!valid_backend(backend)) {
      throw_invalid_argument(fn, "unknown backend " + std::to_string(static_cast<int>(backend)));
    }
    vic_calibrator* created = new vic_calibrator();
    created->backend = backend;
    *calibrator = created;
  });
}

void vic_calibrator_destroy(vic_calibrator* calibrator) { delete calibrator; }

const char* vic_calibrator_errmsg(const vic_calibrator* calibrator) {
  return calibrator == nullptr ? "vic_calibrator_errmsg: calibrator is NULL" : calibrator->error.get();
}

vic_status vic_calibrator_set_int(vic_calibrator* calibrator, vic_option option, int64_t value) {
  return guard(slot_of(calibrator), __func__, [&](const char* fn) {
    require_non_null(fn, calibrator, "calibrator");
    vic::CalibrationOptions& options = calibrator->options;
    switch (option) {
      case VIC_OPT_IMU_MODEL:
        require_range(fn, "VIC_OPT_IMU_MODEL", value, VIC_IMU_CALIBRATED, VIC_IMU_SCALE_MISALIGNMENT_GSENS);
        options.imu_model = static_cast<vic_imu_model>(value);
        return;
      case VIC_OPT_ESTIMATE_TIMESHIFT:
        require_range(fn, "VIC_OPT_ESTIMATE_TIMESHIFT", value, 0, 1);
        options.estimate_timeshift = value != 0;
        return;
      case VIC_OPT_MAX_ITERATIONS:
        require_range(fn, "VIC_OPT_MAX_ITERATIONS", value, 1, std::numeric_limits<int>::max());
        options.max_iterations = static_cast<int>(value);
        return;
      case VIC_OPT_VERBOSE:
        require_range(fn, "VIC_OPT_VERBOSE", value, 0, 1);
        options.verbose = static_cast<int>(value);
        return;
    }
    throw_invalid_argument(fn, "unknown option " + std::to_string(static_cast<int>(option)));
  });
}

vic_status vic_calibrator_set_double(vic_calibrator* calibrator, vic_option option, double value) {
  return guard(slot_of(calibrator), __func__, [&](const char* fn) {
    require_non_null(fn, calibrator, "calibrator");
    // Every option of this version is an integer.
    throw_invalid_argument(fn, "option " + std::to_string(static_cast<int>(option)) +
                                   " is not a floating-point option");
  });
}

vic_status vic_calibrator_get_int(const vic_calibrator* calibrator, vic_option option, int64_t* value) {
  return guard(slot_of(calibrator), __func__, [&](const char* fn) {
    require_non_null(fn, calibrator, "calibrator");
    require_non_null(fn, value, "value");
    const vic::CalibrationOptions& options = calibrator->options;
    switch (option) {
      case VIC_OPT_IMU_MODEL: *value = options.imu_model; return;
      case VIC_OPT_ESTIMATE_TIMESHIFT: *value = options.estimate_timeshift ? 1 : 0; return;
      case VIC_OPT_MAX_ITERATIONS: *value = options.max_iterations; return;
      case VIC_OPT_VERBOSE: *value = options.verbose; return;
    }
    throw_invalid_argument(fn, "unknown option " + std::to_string(static_cast<int>(option)));
  });
}

vic_status vic_calibrator_run(vic_calibrator* calibrator, const vic_dataset* dataset, vic_result** result) {
  return guard(slot_of(calibrator), __func__, [&](const char* fn) {
    require_non_null(fn, calibrator, "calibrator");
    require_non_null(fn, dataset, "dataset");
    require_non_null(fn, result, "result");
    *result = nullptr;
    *result = new vic_result(vic::calibrate(dataset->dataset, calibrator->backend, calibrator->options));
  });
}

}  // extern "C"
