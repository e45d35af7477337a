// vic_result: reading a calibration (or a simulator's ground truth) field by field (vic.h "Result").
#include <string>
#include <vector>

#include "capi/handles.hpp"

using vic::capi::guard;
using vic::capi::require_index;
using vic::capi::require_non_null;
using vic::capi::slot_of;
using vic::capi::throw_invalid_argument;

namespace {

const vic::CalibrationResult& result_of(const char* function, const vic_result* result) {
  require_non_null(function, result, "result");
  return result->result;
}

const vic::CameraCalibration& camera_of(const char* function, const vic_result* result, size_t camera) {
  const vic::CalibrationResult& r = result_of(function, result);
  require_index(function, camera, r.cameras.size(), "camera");
  return r.cameras[camera];
}

// Copies a fixed-size Eigen matrix into a row-major C array.
template <class Matrix>
void copy_row_major(const Matrix& matrix, double* out) {
  for (int r = 0; r < matrix.rows(); ++r) {
    for (int c = 0; c < matrix.cols(); ++c) out[r * matrix.cols() + c] = matrix(r, c);
  }
}

// The result's residual details (vic.h "Residual details"); a result without them is an invalid
// argument of the details' getters.
const vic::ResidualDetails& details_of(const char* function, const vic_result* result) {
  const vic::CalibrationResult& r = result_of(function, result);
  if (!r.details) {
    throw_invalid_argument(function, "the result has no residual details (backend " + r.backend +
                                         "): calibrate with VIC_OPT_KEEP_RESIDUAL_DETAILS = 1 (batch-ml)");
  }
  return *r.details;
}

void require_capacity(const char* function, size_t capacity, size_t count, const char* what) {
  if (capacity < count) {
    throw_invalid_argument(function, "capacity " + std::to_string(capacity) + " is below the " +
                                         std::to_string(count) + " " + what);
  }
}

// The validation statistics at `which` (vic.h "ekf-pem validation"), or null when the result has none.
const vic::InnovationStatistics* validation_or_null(const vic::CalibrationResult& r, vic_validation_point which) {
  const vic::InnovationStatistics* s = which == VIC_VALIDATION_ESTIMATE        ? &r.validation_innovations
                                       : which == VIC_VALIDATION_INITIAL_GUESS ? &r.validation_innovations_initial
                                                                               : nullptr;
  return s != nullptr && s->count > 0 ? s : nullptr;
}

const vic::InnovationStatistics& validation_of(const char* function, const vic_result* result,
                                               vic_validation_point which) {
  const vic::CalibrationResult& r = result_of(function, result);
  if (which != VIC_VALIDATION_ESTIMATE && which != VIC_VALIDATION_INITIAL_GUESS) {
    throw_invalid_argument(function, "unknown vic_validation_point " + std::to_string(static_cast<int>(which)));
  }
  const vic::InnovationStatistics* s = validation_or_null(r, which);
  if (s == nullptr) {
    throw_invalid_argument(function, "the result has no validation statistics " +
                                         std::string(which == VIC_VALIDATION_ESTIMATE ? "" : "at the initial guess ") +
                                         "(backend " + r.backend + "; ekf-pem results have them)");
  }
  return *s;
}

}  // namespace

extern "C" {

void vic_result_destroy(vic_result* result) { delete result; }

const char* vic_result_errmsg(const vic_result* result) {
  return result == nullptr ? "vic_result_errmsg: result is NULL" : result->error.get();
}

const char* vic_result_backend(const vic_result* result) {
  const char* name = nullptr;
  (void)guard(slot_of(result), __func__, [&](const char* fn) { name = result_of(fn, result).backend.c_str(); });
  return name;
}

const char* vic_result_imu_model(const vic_result* result) {
  const char* name = nullptr;
  (void)guard(slot_of(result), __func__,
              [&](const char* fn) { name = vic_imu_model_name(result_of(fn, result).imu_model); });
  return name;
}

int vic_result_converged(const vic_result* result) {
  int converged = 0;
  (void)guard(slot_of(result), __func__,
              [&](const char* fn) { converged = result_of(fn, result).converged ? 1 : 0; });
  return converged;
}

int vic_result_iterations(const vic_result* result) {
  int iterations = 0;
  (void)guard(slot_of(result), __func__, [&](const char* fn) { iterations = result_of(fn, result).iterations; });
  return iterations;
}

double vic_result_runtime_s(const vic_result* result) {
  double runtime_s = 0.0;
  (void)guard(slot_of(result), __func__, [&](const char* fn) { runtime_s = result_of(fn, result).runtime_s; });
  return runtime_s;
}

size_t vic_result_camera_count(const vic_result* result) {
  size_t count = 0;
  (void)guard(slot_of(result), __func__, [&](const char* fn) { count = result_of(fn, result).cameras.size(); });
  return count;
}

vic_status vic_result_T_cam_imu(const vic_result* result, size_t camera, double T_cam_imu[16]) {
  return guard(slot_of(result), __func__, [&](const char* fn) {
    const vic::CameraCalibration& c = camera_of(fn, result, camera);
    require_non_null(fn, T_cam_imu, "T_cam_imu");
    copy_row_major(c.T_cam_imu, T_cam_imu);
  });
}

vic_status vic_result_timeshift(const vic_result* result, size_t camera, double* timeshift_cam_imu) {
  return guard(slot_of(result), __func__, [&](const char* fn) {
    const vic::CameraCalibration& c = camera_of(fn, result, camera);
    require_non_null(fn, timeshift_cam_imu, "timeshift_cam_imu");
    *timeshift_cam_imu = c.timeshift_cam_imu;
  });
}

vic_status vic_result_line_delay(const vic_result* result, size_t camera, int* has_value, double* line_delay) {
  return guard(slot_of(result), __func__, [&](const char* fn) {
    const vic::CameraCalibration& c = camera_of(fn, result, camera);
    require_non_null(fn, has_value, "has_value");
    require_non_null(fn, line_delay, "line_delay");
    *has_value = c.line_delay.has_value() ? 1 : 0;
    *line_delay = c.line_delay.value_or(0.0);
  });
}

vic_status vic_result_sigmas(const vic_result* result, size_t camera, double sigma_rotation_rad[3],
                             double sigma_translation_m[3], double* sigma_timeshift_s) {
  return guard(slot_of(result), __func__, [&](const char* fn) {
    const vic::CameraCalibration& c = camera_of(fn, result, camera);
    if (sigma_rotation_rad != nullptr) copy_row_major(c.sigma_rotation_rad, sigma_rotation_rad);
    if (sigma_translation_m != nullptr) copy_row_major(c.sigma_translation_m, sigma_translation_m);
    if (sigma_timeshift_s != nullptr) *sigma_timeshift_s = c.sigma_timeshift_s;
  });
}

vic_status vic_result_extrinsic_covariance(const vic_result* result, size_t camera, double cov[36]) {
  return guard(slot_of(result), __func__, [&](const char* fn) {
    const vic::CameraCalibration& c = camera_of(fn, result, camera);
    require_non_null(fn, cov, "cov");
    copy_row_major(c.cov_extrinsic, cov);
  });
}

vic_status vic_result_imu_matrix(const vic_result* result, vic_imu_matrix which, double matrix[9]) {
  return guard(slot_of(result), __func__, [&](const char* fn) {
    const vic::CalibrationResult& r = result_of(fn, result);
    require_non_null(fn, matrix, "matrix");
    switch (which) {
      case VIC_MATRIX_GYRO_SCALE_MISALIGNMENT: copy_row_major(r.imu.S_g, matrix); return;
      case VIC_MATRIX_GYRO_G_SENSITIVITY: copy_row_major(r.imu.T_g, matrix); return;
      case VIC_MATRIX_ACCEL_SCALE_MISALIGNMENT: copy_row_major(r.imu.S_a, matrix); return;
    }
    throw_invalid_argument(fn, "unknown IMU matrix " + std::to_string(static_cast<int>(which)));
  });
}

vic_status vic_result_vector3(const vic_result* result, vic_result_vector which, double vector[3]) {
  return guard(slot_of(result), __func__, [&](const char* fn) {
    const vic::CalibrationResult& r = result_of(fn, result);
    require_non_null(fn, vector, "vector");
    switch (which) {
      case VIC_VECTOR_GYRO_BIAS: copy_row_major(r.gyro_bias, vector); return;
      case VIC_VECTOR_ACCEL_BIAS: copy_row_major(r.accel_bias, vector); return;
      case VIC_VECTOR_GRAVITY_TARGET: copy_row_major(r.gravity_target, vector); return;
    }
    throw_invalid_argument(fn, "unknown result vector " + std::to_string(static_cast<int>(which)));
  });
}

vic_status vic_result_residuals(const vic_result* result, double* reprojection_rms_px, double* normalized_cost) {
  return guard(slot_of(result), __func__, [&](const char* fn) {
    const vic::CalibrationResult& r = result_of(fn, result);
    if (reprojection_rms_px != nullptr) *reprojection_rms_px = r.reprojection_rms_px;
    if (normalized_cost != nullptr) *normalized_cost = r.normalized_cost;
  });
}

double vic_result_pixel_sigma_px(const vic_result* result) {
  double sigma = 0.0;
  (void)guard(slot_of(result), __func__, [&](const char* fn) { sigma = result_of(fn, result).pixel_sigma_px; });
  return sigma;
}

int vic_result_outliers_removed(const vic_result* result) {
  int count = 0;
  (void)guard(slot_of(result), __func__, [&](const char* fn) { count = result_of(fn, result).outliers_removed; });
  return count;
}

int vic_result_frames_used(const vic_result* result) {
  int count = 0;
  (void)guard(slot_of(result), __func__, [&](const char* fn) { count = result_of(fn, result).frames_used; });
  return count;
}

int vic_result_frames_dropped(const vic_result* result) {
  int count = 0;
  (void)guard(slot_of(result), __func__, [&](const char* fn) { count = result_of(fn, result).frames_dropped; });
  return count;
}

vic_status vic_result_imu_residuals(const vic_result* result, double* gyro_rms_rad_s, double* accel_rms_m_s2,
                                    double* imu_normalized_cost, double* visual_normalized_cost) {
  return guard(slot_of(result), __func__, [&](const char* fn) {
    const vic::CalibrationResult& r = result_of(fn, result);
    if (gyro_rms_rad_s != nullptr) *gyro_rms_rad_s = r.imu_residuals.gyro_rms_rad_s;
    if (accel_rms_m_s2 != nullptr) *accel_rms_m_s2 = r.imu_residuals.accel_rms_m_s2;
    if (imu_normalized_cost != nullptr) *imu_normalized_cost = r.imu_residuals.normalized_cost;
    if (visual_normalized_cost != nullptr) *visual_normalized_cost = r.visual_normalized_cost;
  });
}

size_t vic_result_group_count(const vic_result* result) {
  size_t count = 0;
  (void)guard(slot_of(result), __func__, [&](const char* fn) { count = result_of(fn, result).observability.size(); });
  return count;
}

vic_status vic_result_group(const vic_result* result, size_t index, const char** name, int* dimension,
                            int* estimated, int* observable, double* worst_sigma, double* threshold,
                            const char** missing_motion) {
  return guard(slot_of(result), __func__, [&](const char* fn) {
    const vic::CalibrationResult& r = result_of(fn, result);
    require_index(fn, index, r.observability.size(), "group");
    const vic::ParameterGroupReport& g = r.observability[index];
    if (name != nullptr) *name = g.name.c_str();
    if (dimension != nullptr) *dimension = g.dimension;
    if (estimated != nullptr) *estimated = g.estimated ? 1 : 0;
    if (observable != nullptr) *observable = g.observable ? 1 : 0;
    if (worst_sigma != nullptr) *worst_sigma = g.worst_sigma;
    if (threshold != nullptr) *threshold = g.threshold;
    if (missing_motion != nullptr) *missing_motion = g.missing_motion.c_str();
  });
}

size_t vic_result_parameter_count(const vic_result* result) {
  size_t count = 0;
  (void)guard(slot_of(result), __func__, [&](const char* fn) { count = result_of(fn, result).parameter_names.size(); });
  return count;
}

const char* vic_result_parameter_name(const vic_result* result, size_t index) {
  const char* name = nullptr;
  (void)guard(slot_of(result), __func__, [&](const char* fn) {
    const vic::CalibrationResult& r = result_of(fn, result);
    require_index(fn, index, r.parameter_names.size(), "parameter");
    name = r.parameter_names[index].c_str();
  });
  return name;
}

vic_status vic_result_parameter_covariance(const vic_result* result, double* cov, size_t capacity) {
  return guard(slot_of(result), __func__, [&](const char* fn) {
    const vic::CalibrationResult& r = result_of(fn, result);
    const size_t n = r.parameter_names.size();
    if (static_cast<size_t>(r.parameter_covariance.rows()) != n ||
        static_cast<size_t>(r.parameter_covariance.cols()) != n) {
      throw vic::Error(VIC_ERROR_INTERNAL, std::string(fn) + ": the covariance is " +
                                               std::to_string(r.parameter_covariance.rows()) + "x" +
                                               std::to_string(r.parameter_covariance.cols()) + " for " +
                                               std::to_string(n) + " parameter names");
    }
    if (n == 0) return;
    require_non_null(fn, cov, "cov");
    if (capacity < n * n) {
      throw_invalid_argument(fn, "capacity " + std::to_string(capacity) + " is below " + std::to_string(n) + " x " +
                                     std::to_string(n));
    }
    for (size_t i = 0; i < n; ++i) {
      for (size_t j = 0; j < n; ++j) {
        cov[i * n + j] = r.parameter_covariance(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
      }
    }
  });
}

vic_status vic_result_corner_residual_count(const vic_result* result, size_t* count) {
  return guard(slot_of(result), __func__, [&](const char* fn) {
    require_non_null(fn, count, "count");
    *count = details_of(fn, result).corners.size();
  });
}

vic_status vic_result_corner_residuals(const vic_result* result, size_t capacity, int32_t* frame_index,
                                       int64_t* stamp_ns, int32_t* point_id, double* uv, double* residual) {
  return guard(slot_of(result), __func__, [&](const char* fn) {
    const std::vector<vic::CornerResidual>& corners = details_of(fn, result).corners;
    require_capacity(fn, capacity, corners.size(), "corner residuals");
    for (size_t i = 0; i < corners.size(); ++i) {
      const vic::CornerResidual& c = corners[i];
      if (frame_index != nullptr) frame_index[i] = c.frame;
      if (stamp_ns != nullptr) stamp_ns[i] = c.t_ns;
      if (point_id != nullptr) point_id[i] = c.point_id;
      if (uv != nullptr) {
        uv[2 * i] = c.u;
        uv[2 * i + 1] = c.v;
      }
      if (residual != nullptr) {
        residual[2 * i] = c.du;
        residual[2 * i + 1] = c.dv;
      }
    }
  });
}

vic_status vic_result_frame_state_count(const vic_result* result, size_t* count) {
  return guard(slot_of(result), __func__, [&](const char* fn) {
    require_non_null(fn, count, "count");
    *count = details_of(fn, result).frames.size();
  });
}

vic_status vic_result_frame_states(const vic_result* result, size_t capacity, int64_t* stamp_ns, double* R_W_B,
                                   double* p_W_B, double* v_W_B, double* gyro_bias, double* accel_bias) {
  return guard(slot_of(result), __func__, [&](const char* fn) {
    const std::vector<vic::FrameStateEstimate>& frames = details_of(fn, result).frames;
    require_capacity(fn, capacity, frames.size(), "frame states");
    for (size_t k = 0; k < frames.size(); ++k) {
      const vic::FrameStateEstimate& f = frames[k];
      if (stamp_ns != nullptr) stamp_ns[k] = f.t_ns;
      if (R_W_B != nullptr) copy_row_major(f.R_W_B, R_W_B + 9 * k);
      if (p_W_B != nullptr) copy_row_major(f.p_W_B, p_W_B + 3 * k);
      if (v_W_B != nullptr) copy_row_major(f.v_W_B, v_W_B + 3 * k);
      if (gyro_bias != nullptr) copy_row_major(f.b_g, gyro_bias + 3 * k);
      if (accel_bias != nullptr) copy_row_major(f.b_a, accel_bias + 3 * k);
    }
  });
}

vic_status vic_result_R_W_T(const vic_result* result, double R_W_T[9]) {
  return guard(slot_of(result), __func__, [&](const char* fn) {
    require_non_null(fn, R_W_T, "R_W_T");
    copy_row_major(details_of(fn, result).R_W_T, R_W_T);
  });
}

int vic_result_has_validation(const vic_result* result, vic_validation_point which) {
  int has = 0;
  (void)guard(slot_of(result), __func__,
              [&](const char* fn) { has = validation_or_null(result_of(fn, result), which) != nullptr ? 1 : 0; });
  return has;
}

vic_status vic_result_validation(const vic_result* result, vic_validation_point which, int* frames, int* count,
                                 double* mean, double* variance, double* ljung_box_q, int* ljung_box_lags,
                                 double* ljung_box_p) {
  return guard(slot_of(result), __func__, [&](const char* fn) {
    const vic::InnovationStatistics& s = validation_of(fn, result, which);
    if (frames != nullptr) *frames = s.frames;
    if (count != nullptr) *count = s.count;
    if (mean != nullptr) *mean = s.mean;
    if (variance != nullptr) *variance = s.variance;
    if (ljung_box_q != nullptr) *ljung_box_q = s.whiteness_q;
    if (ljung_box_lags != nullptr) *ljung_box_lags = s.whiteness_lags;
    if (ljung_box_p != nullptr) *ljung_box_p = s.whiteness_p;
  });
}

vic_status vic_result_validation_histogram(const vic_result* result, vic_validation_point which, size_t capacity,
                                           double* edges, int64_t* counts, double* expected, size_t* bins) {
  return guard(slot_of(result), __func__, [&](const char* fn) {
    const vic::InnovationStatistics& s = validation_of(fn, result, which);
    const size_t n = s.histogram_counts.size();
    if (edges != nullptr || counts != nullptr || expected != nullptr) {
      require_capacity(fn, capacity, n, "histogram bins");
      for (size_t b = 0; b < n; ++b) {
        if (counts != nullptr) counts[b] = s.histogram_counts[b];
        if (expected != nullptr) expected[b] = s.histogram_expected[b];
      }
      if (edges != nullptr) {
        for (size_t b = 0; b <= n; ++b) edges[b] = s.histogram_edges[b];
      }
    }
    if (bins != nullptr) *bins = n;
  });
}

}  // extern "C"
