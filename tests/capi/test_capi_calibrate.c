/* The calibration surface of vic.h, exercised from C99: parameter groups fixed by name, initial
 * values and the pixel sigma; the result's observability, residual statistics, frame counts and
 * parameter covariance; quality gates and their JSON; the Kalibr writer. Truth is what this program
 * sets (a fixed group keeps the value given, a given pixel sigma is the one used) and what the
 * result's other getters say (a gate's figure is the largest sigma they report).
 * Usage: vic_capi_calibrate_test TMP_DIR (a scratch folder; created by the library's writers). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "capi_test_util.h"
#include "vic/vic.h"

/* Occurrences of part in text. */
static int count_of(const char* text, const char* part) {
  int n = 0;
  const char* at = text;
  while (at != NULL && (at = strstr(at, part)) != NULL) {
    ++n;
    at += strlen(part);
  }
  return n;
}

static void test_group_and_gate_names(void) {
  size_t i, j;
  int has_timeshift = 0;
  CHECK(vic_parameter_group_count() >= 7);
  for (i = 0; i < vic_parameter_group_count(); ++i) {
    const char* name = vic_parameter_group_name(i);
    CHECK(name != NULL && name[0] != '\0');
    if (name == NULL) continue;
    if (strcmp(name, "timeshift") == 0) has_timeshift = 1;
    for (j = 0; j < i; ++j) CHECK(strcmp(name, vic_parameter_group_name(j)) != 0);
  }
  CHECK(has_timeshift);
  CHECK(strcmp(vic_parameter_group_name(0), "extrinsic_rotation") == 0);
  CHECK(vic_parameter_group_name(vic_parameter_group_count()) == NULL);

  {
    static const char* const gates[] = {"max_sigma_translation_m", "max_sigma_rotation_rad", "max_sigma_timeshift_s",
                                        "max_reprojection_rms_px", "max_normalized_cost",    "min_timeshift_s",
                                        "max_timeshift_s",         "require_converged"};
    CHECK(vic_gate_count() == sizeof gates / sizeof gates[0]);
    for (i = 0; i < sizeof gates / sizeof gates[0]; ++i) CHECK(strcmp(vic_gate_name(i), gates[i]) == 0);
    CHECK(vic_gate_name(vic_gate_count()) == NULL);
  }
  CHECK_OK(vic_gate_validate("max_sigma_translation_m", 0.001));
  CHECK_OK(vic_gate_validate("min_timeshift_s", -0.5));
  CHECK_OK(vic_gate_validate("require_converged", 1.0));
  CHECK_STATUS(vic_gate_validate("max_sigma_translation", 0.001), VIC_ERROR_INVALID_ARGUMENT);
  CHECK(contains(vic_last_errmsg(), "unknown gate") && contains(vic_last_errmsg(), "max_sigma_translation_m"));
  CHECK_STATUS(vic_gate_validate("max_sigma_rotation_rad", -1.0), VIC_ERROR_INVALID_ARGUMENT);
  CHECK(contains(vic_last_errmsg(), ">= 0"));
  CHECK_STATUS(vic_gate_validate("max_timeshift_s", NAN), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_gate_validate("max_normalized_cost", INFINITY), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_gate_validate("require_converged", 0.5), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_gate_validate(NULL, 1.0), VIC_ERROR_INVALID_ARGUMENT);
}

static void test_calibrator_settings(void) {
  vic_calibrator* calibrator = NULL;
  double value = -1.0;
  int fixed = -1;
  int64_t estimate = -1;
  static const double identity[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  double sheared[16];

  CHECK_OK(vic_calibrator_create(VIC_BACKEND_BATCH_ML, &calibrator));
  if (calibrator == NULL) return;

  /* Floating-point options: defaults, set, read back, range and type checks. */
  CHECK_OK(vic_calibrator_get_double(calibrator, VIC_OPT_PIXEL_SIGMA_PX, &value));
  CHECK(value == 0.0);
  CHECK_OK(vic_calibrator_get_double(calibrator, VIC_OPT_GRAVITY, &value));
  CHECK(value == 9.81);
  CHECK_OK(vic_calibrator_set_double(calibrator, VIC_OPT_PIXEL_SIGMA_PX, 0.75));
  CHECK_OK(vic_calibrator_get_double(calibrator, VIC_OPT_PIXEL_SIGMA_PX, &value));
  CHECK(value == 0.75);
  CHECK_STATUS(vic_calibrator_set_double(calibrator, VIC_OPT_PIXEL_SIGMA_PX, -0.1), VIC_ERROR_INVALID_ARGUMENT);
  CHECK(contains(vic_calibrator_errmsg(calibrator), "VIC_OPT_PIXEL_SIGMA_PX"));
  CHECK_STATUS(vic_calibrator_set_double(calibrator, VIC_OPT_PIXEL_SIGMA_PX, NAN), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_OK(vic_calibrator_get_double(calibrator, VIC_OPT_PIXEL_SIGMA_PX, &value));
  CHECK(value == 0.75);
  CHECK_STATUS(vic_calibrator_set_double(calibrator, VIC_OPT_GRAVITY, 0.0), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_OK(vic_calibrator_set_double(calibrator, VIC_OPT_GRAVITY, 9.80665));
  CHECK_OK(vic_calibrator_get_double(calibrator, VIC_OPT_GRAVITY, &value));
  CHECK(value == 9.80665);
  CHECK_STATUS(vic_calibrator_set_int(calibrator, VIC_OPT_PIXEL_SIGMA_PX, 1), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_calibrator_get_int(calibrator, VIC_OPT_GRAVITY, &estimate), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_calibrator_get_double(calibrator, VIC_OPT_VERBOSE, &value), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_calibrator_get_double(calibrator, VIC_OPT_GRAVITY, NULL), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_calibrator_set_double(calibrator, (vic_option)99, 1.0), VIC_ERROR_INVALID_ARGUMENT);

  /* Groups by name. */
  CHECK_OK(vic_calibrator_group_fixed(calibrator, "timeshift", &fixed));
  CHECK(fixed == 0);
  CHECK_OK(vic_calibrator_fix_group(calibrator, "timeshift"));
  CHECK_OK(vic_calibrator_fix_group(calibrator, "gravity_direction"));
  CHECK_OK(vic_calibrator_group_fixed(calibrator, "timeshift", &fixed));
  CHECK(fixed == 1);
  CHECK_OK(vic_calibrator_free_group(calibrator, "timeshift"));
  CHECK_OK(vic_calibrator_group_fixed(calibrator, "timeshift", &fixed));
  CHECK(fixed == 0);
  CHECK_OK(vic_calibrator_group_fixed(calibrator, "gravity_direction", &fixed));
  CHECK(fixed == 1);
  CHECK_STATUS(vic_calibrator_fix_group(calibrator, "time_shift"), VIC_ERROR_INVALID_ARGUMENT);
  CHECK(contains(vic_calibrator_errmsg(calibrator), "time_shift") &&
        contains(vic_calibrator_errmsg(calibrator), vic_parameter_group_name(vic_parameter_group_count() - 1)));
  CHECK_STATUS(vic_calibrator_fix_group(calibrator, NULL), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_calibrator_fix_group(NULL, "timeshift"), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_calibrator_group_fixed(calibrator, "timeshift", NULL), VIC_ERROR_INVALID_ARGUMENT);

  /* Initial values: a rigid transform only, a finite shift only. */
  CHECK_OK(vic_calibrator_set_initial_T_cam_imu(calibrator, identity));
  memcpy(sheared, identity, sizeof sheared);
  sheared[1] = 0.1;
  CHECK_STATUS(vic_calibrator_set_initial_T_cam_imu(calibrator, sheared), VIC_ERROR_BAD_INPUT);
  CHECK(contains(vic_calibrator_errmsg(calibrator), "rigid"));
  memcpy(sheared, identity, sizeof sheared);
  sheared[12] = 1.0;
  CHECK_STATUS(vic_calibrator_set_initial_T_cam_imu(calibrator, sheared), VIC_ERROR_BAD_INPUT);
  sheared[12] = 0.0;
  sheared[0] = -1.0; /* a reflection */
  CHECK_STATUS(vic_calibrator_set_initial_T_cam_imu(calibrator, sheared), VIC_ERROR_BAD_INPUT);
  CHECK_OK(vic_calibrator_set_initial_T_cam_imu(calibrator, NULL));
  CHECK_OK(vic_calibrator_set_initial_timeshift(calibrator, 0.004));
  CHECK_STATUS(vic_calibrator_set_initial_timeshift(calibrator, NAN), VIC_ERROR_BAD_INPUT);
  CHECK_OK(vic_calibrator_clear_initial_timeshift(calibrator));
  CHECK_STATUS(vic_calibrator_clear_initial_timeshift(NULL), VIC_ERROR_INVALID_ARGUMENT);
  vic_calibrator_destroy(calibrator);
}

/* A calibration with the time shift fixed at a given value and the pixel sigma given: the result
 * keeps both, reports the shift's group as not estimated, and its getters agree with each other. */
static void test_run_with_settings(const vic_dataset* dataset, double true_timeshift) {
  vic_calibrator* calibrator = NULL;
  vic_result* result = NULL;
  vic_status status;
  size_t i, n_groups, n_params;
  double timeshift = 0.0, sigma_rot[3], sigma_trans[3], sigma_shift = -1.0;
  double gyro_rms = -1.0, accel_rms = -1.0, imu_cost = -1.0, visual_cost = -1.0;
  double* cov;
  int found_timeshift = 0;

  CHECK_OK(vic_calibrator_create(VIC_BACKEND_BATCH_ML, &calibrator));
  if (calibrator == NULL) return;
  CHECK_OK(vic_calibrator_fix_group(calibrator, "timeshift"));
  CHECK_OK(vic_calibrator_set_initial_timeshift(calibrator, true_timeshift));
  CHECK_OK(vic_calibrator_set_double(calibrator, VIC_OPT_PIXEL_SIGMA_PX, 0.6));
  status = vic_calibrator_run(calibrator, dataset, &result);
  CHECK(status == VIC_OK);
  if (status != VIC_OK) {
    fprintf(stderr, "vic_calibrator_run: %s\n", vic_calibrator_errmsg(calibrator));
    vic_calibrator_destroy(calibrator);
    return;
  }

  CHECK_OK(vic_result_timeshift(result, 0, &timeshift));
  CHECK(timeshift == true_timeshift);
  CHECK_OK(vic_result_sigmas(result, 0, sigma_rot, sigma_trans, &sigma_shift));
  CHECK(sigma_shift == 0.0);
  CHECK(vic_result_pixel_sigma_px(result) == 0.6);
  CHECK(vic_result_frames_used(result) > 50);
  CHECK(vic_result_frames_used(result) + vic_result_frames_dropped(result) == (int)vic_dataset_frame_count(dataset, 0));
  CHECK(vic_result_outliers_removed(result) >= 0);
  CHECK_OK(vic_result_imu_residuals(result, &gyro_rms, &accel_rms, &imu_cost, &visual_cost));
  CHECK(gyro_rms > 0.0 && gyro_rms < 0.05);
  CHECK(accel_rms > 0.0 && accel_rms < 0.5);
  CHECK(imu_cost > 0.0 && visual_cost > 0.0);
  CHECK_OK(vic_result_imu_residuals(result, NULL, NULL, NULL, NULL));
  printf("fixed-shift run: %d frames used, %d dropped, IMU RMS %.3g rad/s %.3g m/s^2, costs %.3g / %.3g\n",
         vic_result_frames_used(result), vic_result_frames_dropped(result), gyro_rms, accel_rms, imu_cost,
         visual_cost);

  /* Observability: every group reported; timeshift held fixed; the estimated ones determined by the
   * simulation's rich motion. */
  n_groups = vic_result_group_count(result);
  CHECK(n_groups == vic_parameter_group_count());
  for (i = 0; i < n_groups; ++i) {
    const char *name = NULL, *motion = NULL;
    int dimension = 0, estimated = -1, observable = -1;
    double worst = -1.0, threshold = -1.0;
    CHECK_OK(vic_result_group(result, i, &name, &dimension, &estimated, &observable, &worst, &threshold, &motion));
    CHECK(name != NULL && strcmp(name, vic_parameter_group_name(i)) == 0);
    CHECK(dimension >= 1 && motion != NULL);
    if (name != NULL && strcmp(name, "timeshift") == 0) {
      found_timeshift = 1;
      CHECK(estimated == 0);
    }
    if (estimated == 1) {
      CHECK(observable == 1 && worst > 0.0 && worst <= threshold);
      CHECK(motion != NULL && motion[0] == '\0');
    }
  }
  CHECK(found_timeshift);
  CHECK_STATUS(vic_result_group(result, n_groups, NULL, NULL, NULL, NULL, NULL, NULL, NULL),
               VIC_ERROR_INVALID_ARGUMENT);

  /* The covariance: named, symmetric, and its translation diagonal is the reported sigma. */
  n_params = vic_result_parameter_count(result);
  CHECK(n_params >= 8);
  CHECK(vic_result_parameter_name(result, n_params) == NULL);
  cov = (double*)malloc(n_params * n_params * sizeof(double));
  if (cov != NULL) {
    size_t j;
    CHECK_STATUS(vic_result_parameter_covariance(result, cov, n_params * n_params - 1), VIC_ERROR_INVALID_ARGUMENT);
    CHECK_OK(vic_result_parameter_covariance(result, cov, n_params * n_params));
    for (i = 0; i < n_params; ++i) {
      const char* name = vic_result_parameter_name(result, i);
      CHECK(name != NULL && strchr(name, '[') != NULL);
      CHECK(name == NULL || strncmp(name, "timeshift", 9) != 0); /* fixed: not estimated */
      CHECK(cov[i * n_params + i] > 0.0);
      for (j = 0; j < i; ++j) CHECK(fabs(cov[i * n_params + j] - cov[j * n_params + i]) <= 1e-12 * cov[i * n_params + i] + 1e-300);
      if (name != NULL && strncmp(name, "extrinsic_translation[", 22) == 0) {
        const int axis = name[22] - '0';
        CHECK(axis >= 0 && axis < 3);
        if (axis >= 0 && axis < 3) CHECK(fabs(sqrt(cov[i * n_params + i]) - sigma_trans[axis]) <= 1e-9 * sigma_trans[axis]);
      }
    }
    free(cov);
  }
  vic_result_destroy(result);
  vic_calibrator_destroy(calibrator);
}

/* The per-axis RMS (2 rows per corner) of a result's normalised corner residuals; -1 on failure. */
static double details_rms_sigmas(const vic_result* result) {
  size_t n = 0, i;
  double *residual, sum_sq = 0.0;
  if (vic_result_corner_residual_count(result, &n) != VIC_OK || n == 0) return -1.0;
  residual = (double*)malloc(2 * n * sizeof(double));
  if (residual == NULL) return -1.0;
  if (vic_result_corner_residuals(result, n, NULL, NULL, NULL, NULL, residual) != VIC_OK) {
    free(residual);
    return -1.0;
  }
  for (i = 0; i < 2 * n; ++i) sum_sq += residual[i] * residual[i];
  free(residual);
  return sqrt(sum_sq / (2.0 * (double)n));
}

/* Stopped by VIC_OPT_MAX_ITERATIONS, the estimate is the last point linearised: the details' RMS
 * times the pixel sigma is the reprojection RMS to rounding. */
static void test_residual_details_rms_exact(const vic_dataset* dataset) {
  vic_calibrator* calibrator = NULL;
  vic_result* result = NULL;
  double rms_px = 0.0, rms_sigmas;
  CHECK_OK(vic_calibrator_create(VIC_BACKEND_BATCH_ML, &calibrator));
  if (calibrator == NULL) return;
  CHECK_OK(vic_calibrator_set_int(calibrator, VIC_OPT_KEEP_RESIDUAL_DETAILS, 1));
  CHECK_OK(vic_calibrator_set_int(calibrator, VIC_OPT_MAX_ITERATIONS, 2));
  if (vic_calibrator_run(calibrator, dataset, &result) == VIC_OK) {
    CHECK_OK(vic_result_residuals(result, &rms_px, NULL));
    rms_sigmas = details_rms_sigmas(result);
    CHECK(rms_sigmas > 0.0);
    CHECK(fabs(rms_sigmas * vic_result_pixel_sigma_px(result) - rms_px) <= 1e-9 * rms_px);
    printf("residual details after 2 iterations: RMS %.12g px, from the residuals %.12g px\n", rms_px,
           rms_sigmas * vic_result_pixel_sigma_px(result));
  } else {
    fprintf(stderr, "vic_calibrator_run: %s\n", vic_calibrator_errmsg(calibrator));
    CHECK(0);
  }
  vic_result_destroy(result);
  vic_calibrator_destroy(calibrator);
}

/* Residual details (VIC_OPT_KEEP_RESIDUAL_DETAILS): the option's range and type; with it on, one
 * record per corner of the frames in the solve less the outliers removed, each corner's measured uv
 * the dataset's, the per-axis RMS of the normalised residuals times the pixel sigma the reprojection
 * RMS (the converged estimator takes its last step, below one sigma, without re-evaluating the RMS:
 * 1e-5 relative here, exact in test_residual_details_rms_exact), and one state per frame in the solve
 * with the dataset's stamps. */
static void test_residual_details(const vic_dataset* dataset) {
  vic_calibrator* calibrator = NULL;
  vic_result* result = NULL;
  int64_t keep = -1;
  size_t n_corners = 0, n_frames = 0, i, k, f, expected_corners = 0, frame_points = 0;
  int32_t *frame_index, *point_id, *ids;
  int64_t *corner_stamp, *frame_stamp;
  double *uv, *residual, *R_W_B, *p_W_B, *v_W_B, *b_g, *b_a, *frame_uv;
  double rms_px = 0.0, sum_sq = 0.0, R_W_T[9];
  int uv_match = 1, stamps_match = 1, in_order = 1;

  CHECK_OK(vic_calibrator_create(VIC_BACKEND_BATCH_ML, &calibrator));
  if (calibrator == NULL) return;
  CHECK_OK(vic_calibrator_get_int(calibrator, VIC_OPT_KEEP_RESIDUAL_DETAILS, &keep));
  CHECK(keep == 0);
  CHECK_STATUS(vic_calibrator_set_int(calibrator, VIC_OPT_KEEP_RESIDUAL_DETAILS, 2), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_calibrator_set_double(calibrator, VIC_OPT_KEEP_RESIDUAL_DETAILS, 1.0), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_OK(vic_calibrator_set_int(calibrator, VIC_OPT_KEEP_RESIDUAL_DETAILS, 1));
  CHECK_OK(vic_calibrator_get_int(calibrator, VIC_OPT_KEEP_RESIDUAL_DETAILS, &keep));
  CHECK(keep == 1);
  if (vic_calibrator_run(calibrator, dataset, &result) != VIC_OK) {
    fprintf(stderr, "vic_calibrator_run: %s\n", vic_calibrator_errmsg(calibrator));
    CHECK(0);
    vic_calibrator_destroy(calibrator);
    return;
  }
  CHECK_OK(vic_result_corner_residual_count(result, &n_corners));
  CHECK_OK(vic_result_frame_state_count(result, &n_frames));
  CHECK(n_frames == (size_t)vic_result_frames_used(result));
  CHECK_OK(vic_result_residuals(result, &rms_px, NULL));

  frame_index = (int32_t*)malloc(n_corners * sizeof(int32_t));
  point_id = (int32_t*)malloc(n_corners * sizeof(int32_t));
  corner_stamp = (int64_t*)malloc(n_corners * sizeof(int64_t));
  uv = (double*)malloc(2 * n_corners * sizeof(double));
  residual = (double*)malloc(2 * n_corners * sizeof(double));
  frame_stamp = (int64_t*)malloc(n_frames * sizeof(int64_t));
  R_W_B = (double*)malloc(9 * n_frames * sizeof(double));
  p_W_B = (double*)malloc(3 * n_frames * sizeof(double));
  v_W_B = (double*)malloc(3 * n_frames * sizeof(double));
  b_g = (double*)malloc(3 * n_frames * sizeof(double));
  b_a = (double*)malloc(3 * n_frames * sizeof(double));
  if (frame_index && point_id && corner_stamp && uv && residual && frame_stamp && R_W_B && p_W_B && v_W_B && b_g &&
      b_a && n_corners > 0 && n_frames > 0) {
    CHECK_STATUS(vic_result_corner_residuals(result, n_corners - 1, frame_index, NULL, NULL, NULL, NULL),
                 VIC_ERROR_INVALID_ARGUMENT);
    CHECK(contains(vic_result_errmsg(result), "capacity"));
    CHECK_OK(vic_result_corner_residuals(result, n_corners, NULL, NULL, NULL, NULL, NULL));
    CHECK_OK(vic_result_corner_residuals(result, n_corners, frame_index, corner_stamp, point_id, uv, residual));
    CHECK_STATUS(vic_result_frame_states(result, n_frames - 1, frame_stamp, NULL, NULL, NULL, NULL, NULL),
                 VIC_ERROR_INVALID_ARGUMENT);
    CHECK_OK(vic_result_frame_states(result, n_frames, frame_stamp, R_W_B, p_W_B, v_W_B, b_g, b_a));
    CHECK_OK(vic_result_R_W_T(result, R_W_T));
    CHECK(fabs(R_W_T[0] * R_W_T[0] + R_W_T[3] * R_W_T[3] + R_W_T[6] * R_W_T[6] - 1.0) < 1e-12);
    CHECK(fabs(R_W_B[0] * R_W_B[0] + R_W_B[1] * R_W_B[1] + R_W_B[2] * R_W_B[2] - 1.0) < 1e-12);

    /* The states' stamps are the dataset's frame stamps (of the frames in the solve, in order); the
     * corners expected are those frames' points less the outliers. */
    for (f = 0, k = 0; f < vic_dataset_frame_count(dataset, 0) && k < n_frames; ++f) {
      int64_t t_ns = 0;
      size_t n_points = 0;
      CHECK_OK(vic_dataset_get_frame(dataset, 0, f, &t_ns, &n_points));
      if (t_ns == frame_stamp[k]) {
        expected_corners += n_points;
        ++k;
      }
    }
    CHECK(k == n_frames);
    CHECK(expected_corners - (size_t)vic_result_outliers_removed(result) == n_corners);

    /* Every corner: its stamp its frame's, frames in order, its uv the dataset's for its point id. */
    for (i = 0, f = 0; i < n_corners; ++i) {
      int64_t t_ns = 0;
      size_t j;
      int found = 0;
      if (frame_index[i] < 0 || (size_t)frame_index[i] >= n_frames) {
        stamps_match = 0;
        continue;
      }
      if (corner_stamp[i] != frame_stamp[frame_index[i]]) stamps_match = 0;
      if (i > 0 && frame_index[i] < frame_index[i - 1]) in_order = 0;
      sum_sq += residual[2 * i] * residual[2 * i] + residual[2 * i + 1] * residual[2 * i + 1];
      while (f < vic_dataset_frame_count(dataset, 0)) {
        CHECK_OK(vic_dataset_get_frame(dataset, 0, f, &t_ns, &frame_points));
        if (t_ns == corner_stamp[i]) break;
        ++f;
      }
      ids = (int32_t*)malloc((frame_points + 1) * sizeof(int32_t));
      frame_uv = (double*)malloc(2 * (frame_points + 1) * sizeof(double));
      if (ids != NULL && frame_uv != NULL && f < vic_dataset_frame_count(dataset, 0)) {
        CHECK_OK(vic_dataset_get_frame_points(dataset, 0, f, ids, frame_uv, NULL));
        for (j = 0; j < frame_points; ++j) {
          if (ids[j] == point_id[i]) {
            found = frame_uv[2 * j] == uv[2 * i] && frame_uv[2 * j + 1] == uv[2 * i + 1];
            break;
          }
        }
      }
      if (!found) uv_match = 0;
      free(ids);
      free(frame_uv);
    }
    CHECK(stamps_match);
    CHECK(in_order);
    CHECK(uv_match);
    /* Per-axis RMS (2 rows per corner) times the pixel sigma: the reprojection RMS. */
    CHECK(fabs(sqrt(sum_sq / (2.0 * (double)n_corners)) * vic_result_pixel_sigma_px(result) - rms_px) <=
          1e-5 * rms_px);
    CHECK(fabs(details_rms_sigmas(result) - sqrt(sum_sq / (2.0 * (double)n_corners))) <= 1e-12);
    printf("residual details: %zu corners (%d outliers removed), %zu frame states, RMS %.12g px, from the "
           "residuals %.12g sigma x %.12g px\n",
           n_corners, vic_result_outliers_removed(result), n_frames, rms_px, sqrt(sum_sq / (2.0 * (double)n_corners)),
           vic_result_pixel_sigma_px(result));
  } else {
    CHECK(0);
  }
  free(frame_index);
  free(point_id);
  free(corner_stamp);
  free(uv);
  free(residual);
  free(frame_stamp);
  free(R_W_B);
  free(p_W_B);
  free(v_W_B);
  free(b_g);
  free(b_a);
  vic_result_destroy(result);
  vic_calibrator_destroy(calibrator);
}

/* A result calibrated without VIC_OPT_KEEP_RESIDUAL_DETAILS (or a ground truth) has no details:
 * every details getter fails with a message naming the option and leaves its outputs alone. */
static void test_no_residual_details(const vic_result* result) {
  size_t n = 12345;
  int32_t frame_index[1] = {-7};
  int64_t stamp[1] = {-7};
  double R_W_T[9] = {-7};
  CHECK_STATUS(vic_result_corner_residual_count(result, &n), VIC_ERROR_INVALID_ARGUMENT);
  CHECK(n == 12345);
  CHECK(contains(vic_result_errmsg(result), "VIC_OPT_KEEP_RESIDUAL_DETAILS"));
  CHECK(contains(vic_last_errmsg(), "no residual details"));
  CHECK_STATUS(vic_result_corner_residuals(result, 1, frame_index, NULL, NULL, NULL, NULL), VIC_ERROR_INVALID_ARGUMENT);
  CHECK(frame_index[0] == -7);
  CHECK_STATUS(vic_result_frame_state_count(result, &n), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_result_frame_states(result, 1, stamp, NULL, NULL, NULL, NULL, NULL), VIC_ERROR_INVALID_ARGUMENT);
  CHECK(stamp[0] == -7);
  CHECK_STATUS(vic_result_R_W_T(result, R_W_T), VIC_ERROR_INVALID_ARGUMENT);
  CHECK(R_W_T[0] == -7);
  CHECK_STATUS(vic_result_corner_residual_count(NULL, &n), VIC_ERROR_INVALID_ARGUMENT);
}

static void test_gates_and_kalibr(const vic_dataset* dataset, vic_result* result) {
  int passed = -1;
  double actual = -1.0, sigma_rot[3], sigma_trans[3], sigma_shift = 0.0, rms = 0.0, timeshift = 0.0, largest;
  const char* json_before;
  const char* json_after;
  char* before_copy;
  char* text;

  CHECK_OK(vic_result_sigmas(result, 0, sigma_rot, sigma_trans, &sigma_shift));
  CHECK_OK(vic_result_residuals(result, &rms, NULL));
  CHECK_OK(vic_result_timeshift(result, 0, &timeshift));
  largest = fmax(sigma_trans[0], fmax(sigma_trans[1], sigma_trans[2]));

  json_before = vic_result_json(result);
  CHECK(json_before != NULL && !contains(json_before, "\"gates\""));
  before_copy = json_before != NULL ? (char*)malloc(strlen(json_before) + 1) : NULL;
  if (before_copy != NULL) strcpy(before_copy, json_before);

  /* A gate's figure is what the other getters report; passing and failing sides. */
  CHECK_OK(vic_result_check_gate(result, "max_sigma_translation_m", 1.0, &passed, &actual));
  CHECK(passed == 1 && actual == largest);
  CHECK_OK(vic_result_check_gate(result, "max_sigma_translation_m", largest * 0.5, &passed, &actual));
  CHECK(passed == 0);
  CHECK_OK(vic_result_check_gate(result, "max_reprojection_rms_px", rms, &passed, &actual));
  CHECK(passed == 1 && actual == rms); /* the limit itself passes */
  CHECK_OK(vic_result_check_gate(result, "min_timeshift_s", timeshift + 1e-3, &passed, &actual));
  CHECK(passed == 0 && actual == timeshift);
  CHECK_OK(vic_result_check_gate(result, "max_timeshift_s", timeshift + 1e-3, &passed, NULL));
  CHECK(passed == 1);
  CHECK_OK(vic_result_check_gate(result, "max_sigma_timeshift_s", sigma_shift, &passed, &actual));
  CHECK(passed == 1 && actual == sigma_shift);
  CHECK_OK(vic_result_check_gate(result, "require_converged", 1.0, &passed, &actual));
  CHECK(passed == vic_result_converged(result) && actual == (double)vic_result_converged(result));
  CHECK_STATUS(vic_result_check_gate(result, "max_sigma", 1.0, &passed, &actual), VIC_ERROR_INVALID_ARGUMENT);
  CHECK(contains(vic_result_errmsg(result), "unknown gate"));
  CHECK_STATUS(vic_result_check_gate(result, "max_normalized_cost", -2.0, &passed, &actual), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_result_check_gate(NULL, "max_normalized_cost", 2.0, &passed, &actual), VIC_ERROR_INVALID_ARGUMENT);

  /* The JSON now has the gates, one entry per name (the last check of a name), the earlier text
   * still readable. */
  json_after = vic_result_json(result);
  CHECK(json_after != NULL && contains(json_after, "\"gates\""));
  CHECK(count_of(json_after, "\"max_sigma_translation_m\"") == 1);
  CHECK(count_of(json_after, "\"passed\"") == 6);
  CHECK(!contains(json_after, "\"max_normalized_cost\""));
  CHECK(vic_result_json(result) == json_after); /* unchanged until the next check */
  CHECK(before_copy != NULL && json_before != NULL && strcmp(before_copy, json_before) == 0);
  free(before_copy);
  CHECK_OK(vic_result_write_yaml(result, tmp_path("gated.yaml")));
  text = read_file(tmp_path("gated.yaml"));
  CHECK(contains(text, "gates:") && contains(text, "max_sigma_translation_m"));
  free(text);

  /* Kalibr's files. */
  CHECK_OK(vic_result_write_kalibr(result, dataset, tmp_path("kalibr")));
  text = read_file(tmp_path("kalibr/camchain-imucam.yaml"));
  CHECK(contains(text, "cam0:") && contains(text, "T_cam_imu:") && contains(text, "timeshift_cam_imu:") &&
        contains(text, "intrinsics:") && contains(text, "rostopic: /cam0/image_raw"));
  free(text);
  text = read_file(tmp_path("kalibr/imu.yaml"));
  CHECK(contains(text, "imu0:") && contains(text, "gyroscope_noise_density:") && contains(text, "update_rate:"));
  free(text);
  text = read_file(tmp_path("kalibr/results-imucam.txt"));
  CHECK(contains(text, "Calibration results") && contains(text, "T_ci:  (imu0 to cam0)") &&
        contains(text, "timeshift cam0 to imu0: [s] (t_imu = t_cam + shift)") &&
        contains(text, "Gravity vector in target coords: [m/s^2]"));
  free(text);
  CHECK_STATUS(vic_result_write_kalibr(result, NULL, tmp_path("kalibr")), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_result_write_kalibr(result, dataset, ""), VIC_ERROR_INVALID_ARGUMENT);
  /* A folder that is a file. */
  CHECK_STATUS(vic_result_write_kalibr(result, dataset, tmp_path("gated.yaml")), VIC_ERROR_IO);
}

static void test_truth_has_no_diagnostics(vic_result* truth) {
  int passed = -1;
  CHECK(vic_result_group_count(truth) == 0);
  CHECK(vic_result_parameter_count(truth) == 0);
  CHECK_OK(vic_result_parameter_covariance(truth, NULL, 0));
  CHECK(vic_result_frames_used(truth) == 0);
  CHECK(vic_result_pixel_sigma_px(truth) == 0.0);
  CHECK_OK(vic_result_check_gate(truth, "max_sigma_translation_m", 0.0, &passed, NULL));
  CHECK(passed == 1); /* the truth has no uncertainty */
  CHECK(vic_result_group_count(NULL) == 0 && contains(vic_last_errmsg(), "NULL"));
  CHECK(vic_result_parameter_name(NULL, 0) == NULL);
}

/* The model extensions: the options' defaults, ranges and types, groups estimated by name, and a
 * simulated rolling shutter (line_delay 3e-5 s/row, the simulator's truth) recovered within 3 sigma,
 * the sigma read from the result's JSON key sigma_line_delay. */
static void test_model_extensions(void) {
  vic_calibrator* calibrator = NULL;
  vic_dataset* dataset = NULL;
  vic_result* result = NULL;
  vic_robust_loss loss = VIC_ROBUST_LOSS_NONE;
  double value = -1.0, line_delay = 0.0, sigma = 0.0;
  int64_t integer = -1;
  int extra = -1, has_value = 0;
  const char* json;
  const char* key;

  CHECK(strcmp(vic_robust_loss_name(VIC_ROBUST_LOSS_HUBER), "huber") == 0);
  CHECK(vic_robust_loss_name((vic_robust_loss)7) == NULL);
  CHECK_OK(vic_robust_loss_from_name("cauchy", &loss));
  CHECK(loss == VIC_ROBUST_LOSS_CAUCHY);
  CHECK_STATUS(vic_robust_loss_from_name("tukey", &loss), VIC_ERROR_INVALID_ARGUMENT);
  CHECK(contains(vic_last_errmsg(), "tukey") && contains(vic_last_errmsg(), "huber"));

  CHECK_OK(vic_calibrator_create(VIC_BACKEND_BATCH_ML, &calibrator));
  if (calibrator == NULL) return;
  CHECK_OK(vic_calibrator_get_int(calibrator, VIC_OPT_ROBUST_LOSS, &integer));
  CHECK(integer == VIC_ROBUST_LOSS_NONE);
  CHECK_OK(vic_calibrator_set_int(calibrator, VIC_OPT_ROBUST_LOSS, VIC_ROBUST_LOSS_HUBER));
  CHECK_OK(vic_calibrator_get_int(calibrator, VIC_OPT_ROBUST_LOSS, &integer));
  CHECK(integer == VIC_ROBUST_LOSS_HUBER);
  CHECK_STATUS(vic_calibrator_set_int(calibrator, VIC_OPT_ROBUST_LOSS, 3), VIC_ERROR_INVALID_ARGUMENT);
  CHECK(contains(vic_calibrator_errmsg(calibrator), "VIC_OPT_ROBUST_LOSS"));
  CHECK_STATUS(vic_calibrator_set_double(calibrator, VIC_OPT_ROBUST_LOSS, 1.0), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_OK(vic_calibrator_get_double(calibrator, VIC_OPT_ROBUST_THRESHOLD_SIGMAS, &value));
  CHECK(value == 3.0);
  CHECK_OK(vic_calibrator_get_double(calibrator, VIC_OPT_OUTLIER_REJECTION_SIGMAS, &value));
  CHECK(value == 5.0);
  CHECK_OK(vic_calibrator_get_double(calibrator, VIC_OPT_IMU_NOISE_SCALE, &value));
  CHECK(value == 1.0);
  CHECK_OK(vic_calibrator_get_double(calibrator, VIC_OPT_BIAS_WALK_SCALE, &value));
  CHECK(value == 1.0);
  CHECK_OK(vic_calibrator_get_double(calibrator, VIC_OPT_INITIAL_LINE_DELAY, &value));
  CHECK(value == 0.0);
  CHECK_OK(vic_calibrator_set_double(calibrator, VIC_OPT_ROBUST_THRESHOLD_SIGMAS, 2.5));
  CHECK_OK(vic_calibrator_get_double(calibrator, VIC_OPT_ROBUST_THRESHOLD_SIGMAS, &value));
  CHECK(value == 2.5);
  CHECK_STATUS(vic_calibrator_set_double(calibrator, VIC_OPT_ROBUST_THRESHOLD_SIGMAS, 0.0), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_OK(vic_calibrator_set_double(calibrator, VIC_OPT_OUTLIER_REJECTION_SIGMAS, 0.0));
  CHECK_STATUS(vic_calibrator_set_double(calibrator, VIC_OPT_OUTLIER_REJECTION_SIGMAS, -1.0),
               VIC_ERROR_INVALID_ARGUMENT);
  CHECK_OK(vic_calibrator_set_double(calibrator, VIC_OPT_IMU_NOISE_SCALE, 1.5));
  CHECK_OK(vic_calibrator_get_double(calibrator, VIC_OPT_IMU_NOISE_SCALE, &value));
  CHECK(value == 1.5);
  CHECK_STATUS(vic_calibrator_set_double(calibrator, VIC_OPT_IMU_NOISE_SCALE, 0.0), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_calibrator_set_double(calibrator, VIC_OPT_BIAS_WALK_SCALE, NAN), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_OK(vic_calibrator_set_double(calibrator, VIC_OPT_INITIAL_LINE_DELAY, 1e-5));
  CHECK_OK(vic_calibrator_get_double(calibrator, VIC_OPT_INITIAL_LINE_DELAY, &value));
  CHECK(value == 1e-5);
  CHECK_STATUS(vic_calibrator_set_double(calibrator, VIC_OPT_INITIAL_LINE_DELAY, INFINITY),
               VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_calibrator_set_int(calibrator, VIC_OPT_IMU_NOISE_SCALE, 1), VIC_ERROR_INVALID_ARGUMENT);

  CHECK_OK(vic_calibrator_group_extra(calibrator, "line_delay", &extra));
  CHECK(extra == 0);
  CHECK_OK(vic_calibrator_estimate_group(calibrator, "camera_intrinsics"));
  CHECK_OK(vic_calibrator_group_extra(calibrator, "camera_intrinsics", &extra));
  CHECK(extra == 1);
  CHECK_OK(vic_calibrator_unestimate_group(calibrator, "camera_intrinsics"));
  CHECK_OK(vic_calibrator_group_extra(calibrator, "camera_intrinsics", &extra));
  CHECK(extra == 0);
  CHECK_STATUS(vic_calibrator_estimate_group(calibrator, "linedelay"), VIC_ERROR_INVALID_ARGUMENT);
  CHECK(contains(vic_calibrator_errmsg(calibrator), "linedelay") &&
        contains(vic_calibrator_errmsg(calibrator), "line_delay"));
  CHECK_STATUS(vic_calibrator_estimate_group(calibrator, NULL), VIC_ERROR_INVALID_ARGUMENT);
  vic_calibrator_destroy(calibrator);

  /* A rolling shutter recovered (the other options at their defaults). */
  CHECK_OK(vic_simulate("seed: 21\nduration_s: 10\nline_delay: 3.0e-5\n", "rolling", NULL, &dataset, NULL));
  if (dataset == NULL) return;
  CHECK_OK(vic_calibrator_create(VIC_BACKEND_BATCH_ML, &calibrator));
  if (calibrator != NULL) {
    CHECK_OK(vic_calibrator_estimate_group(calibrator, "line_delay"));
    CHECK_OK(vic_calibrator_run(calibrator, dataset, &result));
  }
  if (result != NULL) {
    CHECK_OK(vic_result_line_delay(result, 0, &has_value, &line_delay));
    CHECK(has_value == 1);
    json = vic_result_json(result);
    key = json != NULL ? strstr(json, "\"sigma_line_delay\":") : NULL;
    CHECK(key != NULL);
    if (key != NULL) sigma = strtod(key + strlen("\"sigma_line_delay\":"), NULL);
    CHECK(sigma > 0.0 && sigma < 3e-6);
    CHECK(fabs(line_delay - 3.0e-5) < 3.0 * sigma);
    printf("line delay %.6g s/row (truth 3e-05), sigma %.3g\n", line_delay, sigma);
  }
  vic_result_destroy(result);
  vic_calibrator_destroy(calibrator);
  vic_dataset_destroy(dataset);
}

int main(int argc, char** argv) {
  vic_dataset* dataset = NULL;
  vic_result* truth = NULL;
  vic_calibrator* calibrator = NULL;
  vic_result* result = NULL;
  double true_timeshift = 0.0;
  if (argc != 2 || strlen(argv[1]) >= sizeof tmp_dir) {
    fprintf(stderr, "usage: %s TMP_DIR\n", argv[0]);
    return 2;
  }
  strcpy(tmp_dir, argv[1]);

  test_group_and_gate_names();
  test_calibrator_settings();
  test_model_extensions();

  CHECK_OK(vic_simulate("seed: 5\ntimeshift_cam_imu: 0.004\n", "test", NULL, &dataset, &truth));
  if (dataset != NULL && truth != NULL) {
    CHECK_OK(vic_result_timeshift(truth, 0, &true_timeshift));
    CHECK(true_timeshift == 0.004);
    test_truth_has_no_diagnostics(truth);
    test_run_with_settings(dataset, true_timeshift);
    test_residual_details(dataset);
    test_residual_details_rms_exact(dataset);
    test_no_residual_details(truth);
    CHECK_OK(vic_calibrator_create(VIC_BACKEND_BATCH_ML, &calibrator));
    if (calibrator != NULL && vic_calibrator_run(calibrator, dataset, &result) == VIC_OK) {
      test_no_residual_details(result);
      test_gates_and_kalibr(dataset, result);
    } else {
      CHECK(0);
    }
    vic_result_destroy(result);
    vic_calibrator_destroy(calibrator);
  }
  vic_result_destroy(truth);
  vic_dataset_destroy(dataset);

  printf("%d checks, %d failed\n", checks, failures);
  return failures == 0 ? 0 : 1;
}
