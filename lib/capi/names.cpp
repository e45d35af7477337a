// Names of the ABI's enums as the CLI and the result JSON spell them.
#include <string>

#include "capi/guard.hpp"
#include "estimate/parameter_groups.hpp"
#include "models/imu_model.hpp"

using vic::capi::guard;
using vic::capi::require_non_null;
using vic::capi::throw_invalid_argument;

extern "C" {

const char* vic_imu_model_name(vic_imu_model model) { return vic::imu_model_name(model); }

vic_status vic_imu_model_from_name(const char* name, vic_imu_model* model) {
  return guard(nullptr, __func__, [&](const char* fn) {
    require_non_null(fn, name, "name");
    require_non_null(fn, model, "model");
    if (!vic::imu_model_from_name(name, model)) {
      throw_invalid_argument(fn, std::string("unknown IMU model '") + name +
                                     "' (expected calibrated, scale-misalignment or "
                                     "scale-misalignment-gsens)");
    }
  });
}

const char* vic_backend_name(vic_backend backend) {
  switch (backend) {
    case VIC_BACKEND_BATCH_ML: return "batch-ml";
    case VIC_BACKEND_EKF_PEM: return "ekf-pem";
  }
  return nullptr;
}

vic_status vic_backend_from_name(const char* name, vic_backend* backend) {
  return guard(nullptr, __func__, [&](const char* fn) {
    require_non_null(fn, name, "name");
    require_non_null(fn, backend, "backend");
    for (const vic_backend candidate : {VIC_BACKEND_BATCH_ML, VIC_BACKEND_EKF_PEM}) {
      if (std::string(name) == vic_backend_name(candidate)) {
        *backend = candidate;
        return;
      }
    }
    throw_invalid_argument(fn, std::string("unknown backend '") + name + "' (expected batch-ml or ekf-pem)");
  });
}

size_t vic_parameter_group_count(void) { return static_cast<size_t>(vic::kNumParamGroups); }

const char* vic_parameter_group_name(size_t index) {
  if (index >= static_cast<size_t>(vic::kNumParamGroups)) return nullptr;
  return vic::param_group_name(static_cast<vic::ParamGroup>(index));
}

}  // extern "C"
