// vic_calibrator: a backend and its options; runs the estimator on a dataset (vic.h "Calibration").
#include <Eigen/Core>
#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <string>

#include "capi/handles.hpp"
#include "estimate/parameter_groups.hpp"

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

// The floating-point options that are plain members of CalibrationOptions, with their lower bound
// (VIC_OPT_INITIAL_LINE_DELAY, an optional of any sign, is handled apart).
struct DoubleOption {
  vic_option option;
  const char* name;
  double vic::CalibrationOptions::*member;
  double low;
  bool low_allowed;  // whether value == low is valid
};

constexpr DoubleOption kDoubleOptions[] = {
    {VIC_OPT_PIXEL_SIGMA_PX, "VIC_OPT_PIXEL_SIGMA_PX", &vic::CalibrationOptions::pixel_sigma_px, 0.0, true},
    {VIC_OPT_GRAVITY, "VIC_OPT_GRAVITY", &vic::CalibrationOptions::gravity, 0.0, false},
    {VIC_OPT_ROBUST_THRESHOLD_SIGMAS, "VIC_OPT_ROBUST_THRESHOLD_SIGMAS",
     &vic::CalibrationOptions::robust_threshold_sigmas, 0.0, false},
    {VIC_OPT_OUTLIER_REJECTION_SIGMAS, "VIC_OPT_OUTLIER_REJECTION_SIGMAS",
     &vic::CalibrationOptions::outlier_rejection_sigmas, 0.0, true},
    {VIC_OPT_IMU_NOISE_SCALE, "VIC_OPT_IMU_NOISE_SCALE", &vic::CalibrationOptions::imu_noise_scale, 0.0, false},
    {VIC_OPT_BIAS_WALK_SCALE, "VIC_OPT_BIAS_WALK_SCALE", &vic::CalibrationOptions::bias_walk_scale, 0.0, false},
};

// The table entry of `option`; an integer option or an unknown one is an invalid argument.
const DoubleOption& double_option(const char* function, vic_option option, const char* integer_call) {
  for (const DoubleOption& entry : kDoubleOptions) {
    if (entry.option == option) return entry;
  }
  switch (option) {
    case VIC_OPT_IMU_MODEL:
    case VIC_OPT_ESTIMATE_TIMESHIFT:
    case VIC_OPT_MAX_ITERATIONS:
    case VIC_OPT_VERBOSE:
    case VIC_OPT_ROBUST_LOSS:
    case VIC_OPT_KEEP_RESIDUAL_DETAILS:
      throw_invalid_argument(function, "option " + std::to_string(static_cast<int>(option)) +
                                           " is an integer option (" + integer_call + ")");
    default: break;
  }
  throw_invalid_argument(function, "unknown option " + std::to_string(static_cast<int>(option)));
}

// The group named `name` (parameter_groups.hpp's names; every group the engine defines).
vic::ParamGroup group_of(const char* function, const char* name) {
  require_non_null(function, name, "name");
  std::string known;
  for (int g = 0; g < vic::kNumParamGroups; ++g) {
    const vic::ParamGroup group = static_cast<vic::ParamGroup>(g);
    if (std::string(name) == vic::param_group_name(group)) return group;
    known += (g > 0 ? ", " : "") + std::string(vic::param_group_name(group));
  }
  throw_invalid_argument(function, std::string("unknown parameter group '") + name + "' (expected one of " + known + ")");
}

using RobustLoss = vic::CalibrationOptions::RobustLoss;

RobustLoss robust_loss_of(vic_robust_loss loss) {
  return loss == VIC_ROBUST_LOSS_HUBER ? RobustLoss::kHuber
         : loss == VIC_ROBUST_LOSS_CAUCHY ? RobustLoss::kCauchy
                                          : RobustLoss::kNone;
}

vic_robust_loss robust_loss_enum(RobustLoss loss) {
  return loss == RobustLoss::kHuber ? VIC_ROBUST_LOSS_HUBER
         : loss == RobustLoss::kCauchy ? VIC_ROBUST_LOSS_CAUCHY
                                       : VIC_ROBUST_LOSS_NONE;
}

}  // namespace

extern "C" {

const char* vic_robust_loss_name(vic_robust_loss loss) {
  switch (loss) {
    case VIC_ROBUST_LOSS_NONE: return "none";
    case VIC_ROBUST_LOSS_HUBER: return "huber";
    case VIC_ROBUST_LOSS_CAUCHY: return "cauchy";
  }
  return nullptr;
}

vic_status vic_robust_loss_from_name(const char* name, vic_robust_loss* loss) {
  return guard(nullptr, __func__, [&](const char* fn) {
    require_non_null(fn, name, "name");
    require_non_null(fn, loss, "loss");
    for (const vic_robust_loss candidate : {VIC_ROBUST_LOSS_NONE, VIC_ROBUST_LOSS_HUBER, VIC_ROBUST_LOSS_CAUCHY}) {
      if (std::string(name) == vic_robust_loss_name(candidate)) {
        *loss = candidate;
        return;
      }
    }
    throw_invalid_argument(fn, std::string("unknown robust loss '") + name + "' (expected none, huber or cauchy)");
  });
}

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
      case VIC_OPT_ROBUST_LOSS:
        require_range(fn, "VIC_OPT_ROBUST_LOSS", value, VIC_ROBUST_LOSS_NONE, VIC_ROBUST_LOSS_CAUCHY);
        options.robust_loss = robust_loss_of(static_cast<vic_robust_loss>(value));
        return;
      case VIC_OPT_KEEP_RESIDUAL_DETAILS:
        require_range(fn, "VIC_OPT_KEEP_RESIDUAL_DETAILS", value, 0, 1);
        options.keep_residual_details = value != 0;
        return;
      case VIC_OPT_PIXEL_SIGMA_PX:
      case VIC_OPT_GRAVITY:
      case VIC_OPT_ROBUST_THRESHOLD_SIGMAS:
      case VIC_OPT_OUTLIER_REJECTION_SIGMAS:
      case VIC_OPT_IMU_NOISE_SCALE:
      case VIC_OPT_BIAS_WALK_SCALE:
      case VIC_OPT_INITIAL_LINE_DELAY:
        throw_invalid_argument(fn, "option " + std::to_string(static_cast<int>(option)) +
                                       " is a floating-point option (vic_calibrator_set_double)");
    }
    throw_invalid_argument(fn, "unknown option " + std::to_string(static_cast<int>(option)));
  });
}

vic_status vic_calibrator_set_double(vic_calibrator* calibrator, vic_option option, double value) {
  return guard(slot_of(calibrator), __func__, [&](const char* fn) {
    require_non_null(fn, calibrator, "calibrator");
    vic::CalibrationOptions& options = calibrator->options;
    if (option == VIC_OPT_INITIAL_LINE_DELAY) {
      if (!std::isfinite(value)) throw_invalid_argument(fn, "VIC_OPT_INITIAL_LINE_DELAY must be finite");
      options.initial_line_delay = value;
      return;
    }
    const DoubleOption& entry = double_option(fn, option, "vic_calibrator_set_int");
    if (!std::isfinite(value) || value < entry.low || (!entry.low_allowed && value == entry.low)) {
      throw_invalid_argument(fn, std::string(entry.name) + " = " + std::to_string(value) + " must be finite and " +
                                     (entry.low_allowed ? ">= " : "> ") + std::to_string(entry.low));
    }
    options.*entry.member = value;
  });
}

vic_status vic_calibrator_get_double(const vic_calibrator* calibrator, vic_option option, double* value) {
  return guard(slot_of(calibrator), __func__, [&](const char* fn) {
    require_non_null(fn, calibrator, "calibrator");
    require_non_null(fn, value, "value");
    if (option == VIC_OPT_INITIAL_LINE_DELAY) {
      *value = calibrator->options.initial_line_delay.value_or(0.0);
      return;
    }
    *value = calibrator->options.*double_option(fn, option, "vic_calibrator_get_int").member;
  });
}

namespace {

// The group-mask calls below share one body: set or clear the named group's bit in a mask of
// CalibrationOptions (fixed_groups or extra_groups), or read it.
using GroupMask = unsigned vic::CalibrationOptions::*;

vic_status set_group_bit(vic_calibrator* calibrator, const char* function, const char* name, GroupMask mask,
                         bool on) {
  return guard(slot_of(calibrator), function, [&](const char* fn) {
    require_non_null(fn, calibrator, "calibrator");
    const unsigned bit = vic::param_group_bit(group_of(fn, name));
    unsigned& groups = calibrator->options.*mask;
    groups = on ? (groups | bit) : (groups & ~bit);
  });
}

vic_status get_group_bit(const vic_calibrator* calibrator, const char* function, const char* name, GroupMask mask,
                         int* out, const char* out_name) {
  return guard(slot_of(calibrator), function, [&](const char* fn) {
    require_non_null(fn, calibrator, "calibrator");
    require_non_null(fn, out, out_name);
    *out = (calibrator->options.*mask & vic::param_group_bit(group_of(fn, name))) != 0 ? 1 : 0;
  });
}

}  // namespace

vic_status vic_calibrator_fix_group(vic_calibrator* calibrator, const char* name) {
  return set_group_bit(calibrator, __func__, name, &vic::CalibrationOptions::fixed_groups, true);
}

vic_status vic_calibrator_free_group(vic_calibrator* calibrator, const char* name) {
  return set_group_bit(calibrator, __func__, name, &vic::CalibrationOptions::fixed_groups, false);
}

vic_status vic_calibrator_group_fixed(const vic_calibrator* calibrator, const char* name, int* fixed) {
  return get_group_bit(calibrator, __func__, name, &vic::CalibrationOptions::fixed_groups, fixed, "fixed");
}

vic_status vic_calibrator_estimate_group(vic_calibrator* calibrator, const char* name) {
  return set_group_bit(calibrator, __func__, name, &vic::CalibrationOptions::extra_groups, true);
}

vic_status vic_calibrator_unestimate_group(vic_calibrator* calibrator, const char* name) {
  return set_group_bit(calibrator, __func__, name, &vic::CalibrationOptions::extra_groups, false);
}

vic_status vic_calibrator_group_extra(const vic_calibrator* calibrator, const char* name, int* extra) {
  return get_group_bit(calibrator, __func__, name, &vic::CalibrationOptions::extra_groups, extra, "extra");
}

vic_status vic_calibrator_set_initial_T_cam_imu(vic_calibrator* calibrator, const double T_cam_imu[16]) {
  return guard(slot_of(calibrator), __func__, [&](const char* fn) {
    require_non_null(fn, calibrator, "calibrator");
    if (T_cam_imu == nullptr) {
      calibrator->options.initial_T_cam_imu.reset();
      return;
    }
    const Eigen::Matrix4d T = Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(T_cam_imu);
    if (!T.allFinite()) vic::throw_bad_input(fn, 0, "T_cam_imu has a value that is not finite");
    const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
    if (T.row(3) != Eigen::RowVector4d(0, 0, 0, 1) ||
        (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 || R.determinant() < 0.0) {
      vic::throw_bad_input(fn, 0,
                           "T_cam_imu is not a rigid transform (rotation block not orthonormal with det +1, or "
                           "last row not [0, 0, 0, 1])");
    }
    calibrator->options.initial_T_cam_imu = T;
  });
}

vic_status vic_calibrator_set_initial_timeshift(vic_calibrator* calibrator, double timeshift_cam_imu) {
  return guard(slot_of(calibrator), __func__, [&](const char* fn) {
    require_non_null(fn, calibrator, "calibrator");
    if (!std::isfinite(timeshift_cam_imu)) vic::throw_bad_input(fn, 0, "timeshift_cam_imu is not finite");
    calibrator->options.initial_timeshift = timeshift_cam_imu;
  });
}

vic_status vic_calibrator_clear_initial_timeshift(vic_calibrator* calibrator) {
  return guard(slot_of(calibrator), __func__, [&](const char* fn) {
    require_non_null(fn, calibrator, "calibrator");
    calibrator->options.initial_timeshift.reset();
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
      case VIC_OPT_ROBUST_LOSS: *value = robust_loss_enum(options.robust_loss); return;
      case VIC_OPT_KEEP_RESIDUAL_DETAILS: *value = options.keep_residual_details ? 1 : 0; return;
      case VIC_OPT_PIXEL_SIGMA_PX:
      case VIC_OPT_GRAVITY:
      case VIC_OPT_ROBUST_THRESHOLD_SIGMAS:
      case VIC_OPT_OUTLIER_REJECTION_SIGMAS:
      case VIC_OPT_IMU_NOISE_SCALE:
      case VIC_OPT_BIAS_WALK_SCALE:
      case VIC_OPT_INITIAL_LINE_DELAY:
        throw_invalid_argument(fn, "option " + std::to_string(static_cast<int>(option)) +
                                       " is a floating-point option (vic_calibrator_get_double)");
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
