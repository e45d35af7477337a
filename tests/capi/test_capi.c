/* The whole C ABI of vic.h, exercised from C99: every function, its results and its error paths.
 * Usage: vic_capi_test TMP_DIR (a scratch folder; created by the library's writers as needed). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vic/vic.h"

#include "capi_test_util.h"

/* ------------------------------------------------------------------------------------------------ */

static void test_version_and_status(void) {
  char expected[64];
  vic_status status;
  const char* seen[VIC_ERROR_INTERNAL + 1];
  int i, j;
  CHECK(vic_version_number() == VIC_VERSION_NUMBER);
  CHECK(VIC_VERSION_NUMBER == VIC_VERSION_MAJOR * 10000 + VIC_VERSION_MINOR * 100 + VIC_VERSION_PATCH);
  sprintf(expected, "%d.%d.%d", VIC_VERSION_MAJOR, VIC_VERSION_MINOR, VIC_VERSION_PATCH);
  CHECK(strcmp(vic_version_string(), expected) == 0);

  /* The pinned values. */
  CHECK(VIC_OK == 0 && VIC_ERROR_INVALID_ARGUMENT == 1 && VIC_ERROR_BAD_INPUT == 2 && VIC_ERROR_IO == 3);
  CHECK(VIC_ERROR_NOT_OBSERVABLE == 4 && VIC_ERROR_DIVERGED == 5 && VIC_ERROR_NOT_IMPLEMENTED == 6);
  CHECK(VIC_ERROR_OUT_OF_MEMORY == 7 && VIC_ERROR_INTERNAL == 8);
  for (i = 0; i <= VIC_ERROR_INTERNAL; ++i) {
    status = (vic_status)i;
    seen[i] = vic_status_string(status);
    CHECK(seen[i] != NULL && seen[i][0] != '\0');
    for (j = 0; j < i; ++j) CHECK(strcmp(seen[i], seen[j]) != 0);
  }
  CHECK(strcmp(vic_status_string(VIC_OK), "ok") == 0);
  CHECK(strcmp(vic_status_string(VIC_ERROR_BAD_INPUT), "bad input") == 0);
  CHECK(strcmp(vic_status_string(VIC_ERROR_NOT_IMPLEMENTED), "not implemented") == 0);
  CHECK(vic_status_string((vic_status)99) != NULL);
}

static void test_names(void) {
  vic_imu_model model = VIC_IMU_CALIBRATED;
  vic_backend backend = VIC_BACKEND_BATCH_ML;
  int i;
  const char* imu_names[3] = {"calibrated", "scale-misalignment", "scale-misalignment-gsens"};
  for (i = 0; i < 3; ++i) {
    CHECK(strcmp(vic_imu_model_name((vic_imu_model)i), imu_names[i]) == 0);
    CHECK_OK(vic_imu_model_from_name(imu_names[i], &model));
    CHECK(model == (vic_imu_model)i);
  }
  CHECK(vic_imu_model_name((vic_imu_model)3) == NULL);
  CHECK_STATUS(vic_imu_model_from_name("scale", &model), VIC_ERROR_INVALID_ARGUMENT);
  CHECK(contains(vic_last_errmsg(), "scale"));
  CHECK_STATUS(vic_imu_model_from_name(NULL, &model), VIC_ERROR_INVALID_ARGUMENT);
  CHECK(contains(vic_last_errmsg(), "NULL"));
  CHECK_STATUS(vic_imu_model_from_name("calibrated", NULL), VIC_ERROR_INVALID_ARGUMENT);

  CHECK(strcmp(vic_backend_name(VIC_BACKEND_BATCH_ML), "batch-ml") == 0);
  CHECK(strcmp(vic_backend_name(VIC_BACKEND_EKF_PEM), "ekf-pem") == 0);
  CHECK(vic_backend_name((vic_backend)2) == NULL);
  CHECK_OK(vic_backend_from_name("ekf-pem", &backend));
  CHECK(backend == VIC_BACKEND_EKF_PEM);
  CHECK_OK(vic_backend_from_name("batch-ml", &backend));
  CHECK(backend == VIC_BACKEND_BATCH_ML);
  CHECK_STATUS(vic_backend_from_name("kalibr", &backend), VIC_ERROR_INVALID_ARGUMENT);
  CHECK(contains(vic_last_errmsg(), "kalibr"));
  CHECK_STATUS(vic_backend_from_name(NULL, &backend), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_backend_from_name("ekf-pem", NULL), VIC_ERROR_INVALID_ARGUMENT);
}

/* ------------------------------------------------------------------------------------------------ */
/* A dataset built by hand: EuRoC cam0 intrinsics, a 6x6 AprilGrid, 50 IMU samples, 4 frames.       */

#define N_IMU 50
#define N_FRAMES 4
#define N_POINTS 6

static const double cam_params[8] = {458.654, 457.296, 367.215, 248.375,
                                     -0.28340811, 0.07395907, 0.00019359, 1.76187114e-05};
static int64_t imu_t[N_IMU];
static double imu_gyro[N_IMU * 3];
static double imu_accel[N_IMU * 3];
static int64_t frame_t[N_FRAMES];
static int32_t frame_ids[N_FRAMES][N_POINTS];
static double frame_uv[N_FRAMES][N_POINTS * 2];
static double frame_p[N_FRAMES][N_POINTS * 3];

/* Kalibr's AprilGrid point position (conventions "Dataset folder"): 6x6 tags, 0.088 m, spacing 0.3. */
static void aprilgrid_point(int id, double p[3]) {
  const int tag_cols = 6;
  const double size = 0.088, spacing = 0.3;
  const int r = id / (2 * tag_cols), c = id % (2 * tag_cols);
  p[0] = (c / 2) * (1.0 + spacing) * size + (c % 2) * size;
  p[1] = (r / 2) * (1.0 + spacing) * size + (r % 2) * size;
  p[2] = 0.0;
}

static void make_handmade_data(void) {
  int i, f, k;
  for (i = 0; i < N_IMU; ++i) {
    imu_t[i] = 1403715273262142976LL + (int64_t)i * 5000000LL;
    for (k = 0; k < 3; ++k) {
      imu_gyro[3 * i + k] = 0.1 * sin(0.37 * i + k) + 1e-3 / 3.0;
      imu_accel[3 * i + k] = (k == 2 ? 9.81 : 0.0) + 0.2 * cos(0.21 * i * (k + 1)) + 1.0 / 7.0;
    }
  }
  for (f = 0; f < N_FRAMES; ++f) {
    frame_t[f] = imu_t[0] + 20000000LL + (int64_t)f * 50000000LL;
    for (i = 0; i < N_POINTS; ++i) {
      frame_ids[f][i] = (int32_t)(7 * i + f);
      frame_uv[f][2 * i] = 100.0 + 37.25 * i + f / 3.0;
      frame_uv[f][2 * i + 1] = 60.0 + 41.5 * i + f / 7.0;
      aprilgrid_point(frame_ids[f][i], &frame_p[f][3 * i]);
    }
  }
}

static void fill_handmade(vic_dataset* dataset) {
  int f;
  CHECK_OK(vic_dataset_set_camera(dataset, 0, "cam0", VIC_CAMERA_PINHOLE_RADTAN, cam_params, 8, 752, 480));
  CHECK_OK(vic_dataset_set_target_aprilgrid(dataset, 6, 6, 0.088, 0.3, 2));
  CHECK_OK(vic_dataset_set_imu_noise(dataset, 1.6968e-04, 1.9393e-05, 2.0e-3, 3.0e-3, 200.0));
  /* In two calls: the stamps must increase across calls too. */
  CHECK_OK(vic_dataset_add_imu(dataset, 20, imu_t, imu_gyro, imu_accel));
  CHECK_OK(vic_dataset_add_imu(dataset, N_IMU - 20, imu_t + 20, imu_gyro + 60, imu_accel + 60));
  for (f = 0; f < N_FRAMES; ++f) {
    CHECK_OK(vic_dataset_add_frame(dataset, 0, frame_t[f], N_POINTS, frame_ids[f], frame_uv[f], frame_p[f]));
  }
}

/* Reads every field back and compares it bit for bit with the data put in. */
static void check_handmade(const vic_dataset* dataset) {
  int64_t t[N_IMU];
  double gyro[N_IMU * 3], accel[N_IMU * 3], params[8], size, spacing, noise[5];
  int32_t ids[N_POINTS];
  double uv[N_POINTS * 2], p[N_POINTS * 3];
  const char* name = NULL;
  vic_camera_model model = VIC_CAMERA_PINHOLE;
  vic_target_type type = VIC_TARGET_CHECKERBOARD;
  size_t n_params = 8, n_points = 0;
  int width = 0, height = 0, rows = 0, cols = 0, border_bits = 0, f;
  int64_t stamp = 0;

  CHECK(vic_dataset_imu_count(dataset) == N_IMU);
  CHECK(vic_dataset_camera_count(dataset) == 1);
  CHECK(vic_dataset_frame_count(dataset, 0) == N_FRAMES);
  CHECK(vic_dataset_corner_count(dataset, 0) == N_FRAMES * N_POINTS);

  CHECK_OK(vic_dataset_get_imu(dataset, 0, N_IMU, t, gyro, accel));
  CHECK(memcmp(t, imu_t, sizeof t) == 0);
  CHECK(memcmp(gyro, imu_gyro, sizeof gyro) == 0);
  CHECK(memcmp(accel, imu_accel, sizeof accel) == 0);
  /* A sub-range, with only some outputs. */
  CHECK_OK(vic_dataset_get_imu(dataset, 10, 5, t, NULL, NULL));
  CHECK(memcmp(t, imu_t + 10, 5 * sizeof t[0]) == 0);
  CHECK_OK(vic_dataset_get_imu(dataset, N_IMU, 0, NULL, NULL, NULL));

  for (f = 0; f < N_FRAMES; ++f) {
    CHECK_OK(vic_dataset_get_frame(dataset, 0, (size_t)f, &stamp, &n_points));
    CHECK(stamp == frame_t[f]);
    CHECK(n_points == N_POINTS);
    CHECK_OK(vic_dataset_get_frame_points(dataset, 0, (size_t)f, ids, uv, p));
    CHECK(memcmp(ids, frame_ids[f], sizeof ids) == 0);
    CHECK(memcmp(uv, frame_uv[f], sizeof uv) == 0);
    CHECK(memcmp(p, frame_p[f], sizeof p) == 0);
  }

  CHECK_OK(vic_dataset_get_camera(dataset, 0, &name, &model, params, &n_params, &width, &height));
  CHECK(name != NULL && strcmp(name, "cam0") == 0);
  CHECK(model == VIC_CAMERA_PINHOLE_RADTAN);
  CHECK(n_params == 8);
  CHECK(memcmp(params, cam_params, sizeof params) == 0);
  CHECK(width == 752 && height == 480);
  n_params = 0;
  CHECK_OK(vic_dataset_get_camera(dataset, 0, NULL, NULL, NULL, &n_params, NULL, NULL));
  CHECK(n_params == 8);

  CHECK_OK(vic_dataset_get_target(dataset, &type, &rows, &cols, &size, &spacing, &border_bits));
  CHECK(type == VIC_TARGET_APRILGRID && rows == 6 && cols == 6 && border_bits == 2);
  CHECK(size == 0.088 && spacing == 0.3);

  CHECK_OK(vic_dataset_get_imu_noise(dataset, &noise[0], &noise[1], &noise[2], &noise[3], &noise[4]));
  CHECK(noise[0] == 1.6968e-04 && noise[1] == 1.9393e-05 && noise[2] == 2.0e-3 && noise[3] == 3.0e-3);
  CHECK(noise[4] == 200.0);
}

/* Every error path of the dataset calls; a failed call leaves the dataset as it was. */
static void test_dataset_errors(vic_dataset* dataset) {
  int64_t t2[2];
  double g2[6] = {0, 0, 0, 0, 0, 0}, a2[6] = {0, 0, 9.81, 0, 0, 9.81};
  int32_t ids[2] = {0, 1}, dup_ids[2] = {3, 3};
  double uv[4] = {10, 10, 20, 20}, p[6] = {0, 0, 0, 0.088, 0, 0};
  double params[8];
  size_t n_params = 3;
  const size_t imu_before = vic_dataset_imu_count(dataset);
  const size_t frames_before = vic_dataset_frame_count(dataset, 0);

  /* NULL handle: INVALID_ARGUMENT with the thread's message, zero counts. */
  CHECK_STATUS(vic_dataset_create(NULL), VIC_ERROR_INVALID_ARGUMENT);
  CHECK(contains(vic_last_errmsg(), "NULL"));
  CHECK_STATUS(vic_dataset_add_imu(NULL, 1, imu_t, imu_gyro, imu_accel), VIC_ERROR_INVALID_ARGUMENT);
  CHECK(contains(vic_last_errmsg(), "vic_dataset_add_imu") && contains(vic_last_errmsg(), "dataset"));
  CHECK_STATUS(vic_dataset_set_camera(NULL, 0, NULL, VIC_CAMERA_PINHOLE, cam_params, 4, 10, 10),
               VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_dataset_add_frame(NULL, 0, 1, 2, ids, uv, p), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_dataset_set_target_aprilgrid(NULL, 6, 6, 0.088, 0.3, 2), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_dataset_set_target_checkerboard(NULL, 6, 7, 0.05, 0.05), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_dataset_set_imu_noise(NULL, 1, 1, 1, 1, 200), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_dataset_get_imu(NULL, 0, 0, NULL, NULL, NULL), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_dataset_get_frame(NULL, 0, 0, NULL, NULL), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_dataset_get_frame_points(NULL, 0, 0, NULL, NULL, NULL), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_dataset_get_camera(NULL, 0, NULL, NULL, NULL, NULL, NULL, NULL), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_dataset_get_target(NULL, NULL, NULL, NULL, NULL, NULL, NULL), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_dataset_get_imu_noise(NULL, NULL, NULL, NULL, NULL, NULL), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_dataset_write(NULL, tmp_path("never")), VIC_ERROR_INVALID_ARGUMENT);
  CHECK(vic_dataset_imu_count(NULL) == 0);
  CHECK(vic_dataset_camera_count(NULL) == 0);
  CHECK(vic_dataset_frame_count(NULL, 0) == 0);
  CHECK(vic_dataset_corner_count(NULL, 0) == 0);
  CHECK(contains(vic_last_errmsg(), "NULL"));
  CHECK(vic_dataset_errmsg(NULL) != NULL);
  vic_dataset_destroy(NULL);

  /* IMU samples: NULL arrays, stamps not increasing (within a call and across calls), NaN, inf. */
  CHECK_STATUS(vic_dataset_add_imu(dataset, 1, NULL, g2, a2), VIC_ERROR_INVALID_ARGUMENT);
  CHECK(contains(vic_dataset_errmsg(dataset), "t_ns"));
  CHECK(strcmp(vic_dataset_errmsg(dataset), vic_last_errmsg()) == 0);
  CHECK_STATUS(vic_dataset_add_imu(dataset, 1, t2, NULL, a2), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_dataset_add_imu(dataset, 1, t2, g2, NULL), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_OK(vic_dataset_add_imu(dataset, 0, NULL, NULL, NULL));
  t2[0] = imu_t[N_IMU - 1];
  t2[1] = imu_t[N_IMU - 1] + 5000000LL;
  CHECK_STATUS(vic_dataset_add_imu(dataset, 2, t2, g2, a2), VIC_ERROR_BAD_INPUT);
  CHECK(contains(vic_dataset_errmsg(dataset), "sample 0"));
  t2[0] = imu_t[N_IMU - 1] + 5000000LL;
  t2[1] = t2[0];
  CHECK_STATUS(vic_dataset_add_imu(dataset, 2, t2, g2, a2), VIC_ERROR_BAD_INPUT);
  CHECK(contains(vic_dataset_errmsg(dataset), "sample 1"));
  t2[1] = t2[0] + 5000000LL;
  g2[4] = NAN;
  CHECK_STATUS(vic_dataset_add_imu(dataset, 2, t2, g2, a2), VIC_ERROR_BAD_INPUT);
  CHECK(contains(vic_dataset_errmsg(dataset), "sample 1"));
  g2[4] = 0.0;
  a2[0] = INFINITY;
  CHECK_STATUS(vic_dataset_add_imu(dataset, 2, t2, g2, a2), VIC_ERROR_BAD_INPUT);
  a2[0] = 0.0;
  CHECK(vic_dataset_imu_count(dataset) == imu_before);

  /* Cameras: index beyond the count, unknown model, NULL params, wrong count, impossible values. */
  CHECK_STATUS(vic_dataset_set_camera(dataset, 2, NULL, VIC_CAMERA_PINHOLE, cam_params, 4, 752, 480),
               VIC_ERROR_INVALID_ARGUMENT);
  CHECK(contains(vic_dataset_errmsg(dataset), "camera 2"));
  CHECK_STATUS(vic_dataset_set_camera(dataset, 0, NULL, (vic_camera_model)42, cam_params, 4, 752, 480),
               VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_dataset_set_camera(dataset, 0, NULL, VIC_CAMERA_PINHOLE, NULL, 4, 752, 480),
               VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_dataset_set_camera(dataset, 0, NULL, VIC_CAMERA_PINHOLE_RADTAN, cam_params, 4, 752, 480),
               VIC_ERROR_BAD_INPUT);
  CHECK_STATUS(vic_dataset_set_camera(dataset, 0, NULL, VIC_CAMERA_PINHOLE_RADTAN, cam_params, 8, 0, 480),
               VIC_ERROR_BAD_INPUT);
  CHECK_STATUS(vic_dataset_set_camera(dataset, 0, NULL, VIC_CAMERA_PINHOLE_RADTAN, cam_params, 8, 752, -1),
               VIC_ERROR_BAD_INPUT);
  memcpy(params, cam_params, sizeof params);
  params[0] = -458.0;
  CHECK_STATUS(vic_dataset_set_camera(dataset, 0, NULL, VIC_CAMERA_PINHOLE_RADTAN, params, 8, 752, 480),
               VIC_ERROR_BAD_INPUT);
  CHECK(vic_dataset_errmsg(dataset)[0] != '\0');
  params[0] = NAN;
  CHECK_STATUS(vic_dataset_set_camera(dataset, 0, NULL, VIC_CAMERA_PINHOLE_RADTAN, params, 8, 752, 480),
               VIC_ERROR_BAD_INPUT);
  CHECK_STATUS(vic_dataset_set_camera(dataset, 0, "", VIC_CAMERA_PINHOLE_RADTAN, cam_params, 8, 752, 480),
               VIC_ERROR_INVALID_ARGUMENT);

  /* Frames: camera out of range, empty, NULL arrays, stamp not increasing, repeated id, NaN. */
  CHECK_STATUS(vic_dataset_add_frame(dataset, 1, frame_t[N_FRAMES - 1] + 1, 2, ids, uv, p),
               VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_dataset_add_frame(dataset, 0, frame_t[N_FRAMES - 1] + 1, 0, ids, uv, p),
               VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_dataset_add_frame(dataset, 0, frame_t[N_FRAMES - 1] + 1, 2, NULL, uv, p),
               VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_dataset_add_frame(dataset, 0, frame_t[N_FRAMES - 1] + 1, 2, ids, NULL, p),
               VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_dataset_add_frame(dataset, 0, frame_t[N_FRAMES - 1] + 1, 2, ids, uv, NULL),
               VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_dataset_add_frame(dataset, 0, frame_t[N_FRAMES - 1], 2, ids, uv, p), VIC_ERROR_BAD_INPUT);
  CHECK_STATUS(vic_dataset_add_frame(dataset, 0, frame_t[N_FRAMES - 1] + 1, 2, dup_ids, uv, p),
               VIC_ERROR_BAD_INPUT);
  CHECK(contains(vic_dataset_errmsg(dataset), "3"));
  uv[3] = NAN;
  CHECK_STATUS(vic_dataset_add_frame(dataset, 0, frame_t[N_FRAMES - 1] + 1, 2, ids, uv, p), VIC_ERROR_BAD_INPUT);
  uv[3] = 20.0;
  p[2] = -INFINITY;
  CHECK_STATUS(vic_dataset_add_frame(dataset, 0, frame_t[N_FRAMES - 1] + 1, 2, ids, uv, p), VIC_ERROR_BAD_INPUT);
  CHECK(vic_dataset_frame_count(dataset, 0) == frames_before);

  /* Targets and IMU noise: impossible values. */
  CHECK_STATUS(vic_dataset_set_target_aprilgrid(dataset, 0, 6, 0.088, 0.3, 2), VIC_ERROR_BAD_INPUT);
  CHECK_STATUS(vic_dataset_set_target_aprilgrid(dataset, 6, 6, -0.088, 0.3, 2), VIC_ERROR_BAD_INPUT);
  CHECK_STATUS(vic_dataset_set_target_aprilgrid(dataset, 6, 6, NAN, 0.3, 2), VIC_ERROR_BAD_INPUT);
  CHECK_STATUS(vic_dataset_set_target_aprilgrid(dataset, 6, 6, 0.088, 0.3, 5), VIC_ERROR_BAD_INPUT);
  CHECK_STATUS(vic_dataset_set_target_checkerboard(dataset, 6, 7, 0.0, 0.05), VIC_ERROR_BAD_INPUT);
  CHECK_STATUS(vic_dataset_set_target_checkerboard(dataset, 6, 7, 0.05, INFINITY), VIC_ERROR_BAD_INPUT);
  CHECK_STATUS(vic_dataset_set_imu_noise(dataset, -1.0, 1e-5, 2e-3, 3e-3, 200.0), VIC_ERROR_BAD_INPUT);
  CHECK(contains(vic_dataset_errmsg(dataset), "gyroscope_noise_density"));
  CHECK_STATUS(vic_dataset_set_imu_noise(dataset, 1e-4, NAN, 2e-3, 3e-3, 200.0), VIC_ERROR_BAD_INPUT);
  CHECK_STATUS(vic_dataset_set_imu_noise(dataset, 1e-4, 1e-5, 2e-3, 3e-3, 0.0), VIC_ERROR_BAD_INPUT);

  /* Getters: ranges, capacities. */
  CHECK_STATUS(vic_dataset_get_imu(dataset, 0, N_IMU + 1, NULL, NULL, NULL), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_dataset_get_imu(dataset, N_IMU + 1, 0, NULL, NULL, NULL), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_dataset_get_imu(dataset, (size_t)-1, 2, NULL, NULL, NULL), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_dataset_get_frame(dataset, 0, N_FRAMES, NULL, NULL), VIC_ERROR_INVALID_ARGUMENT);
  CHECK(contains(vic_dataset_errmsg(dataset), "frame"));
  CHECK_STATUS(vic_dataset_get_frame(dataset, 1, 0, NULL, NULL), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_dataset_get_frame_points(dataset, 0, N_FRAMES, NULL, NULL, NULL), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_dataset_get_camera(dataset, 1, NULL, NULL, NULL, NULL, NULL, NULL), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_dataset_get_camera(dataset, 0, NULL, NULL, params, NULL, NULL, NULL), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_dataset_get_camera(dataset, 0, NULL, NULL, params, &n_params, NULL, NULL),
               VIC_ERROR_INVALID_ARGUMENT);
  CHECK(n_params == 8);
  CHECK(vic_dataset_frame_count(dataset, 5) == 0);
  CHECK(contains(vic_dataset_errmsg(dataset), "camera 5"));
  CHECK(vic_dataset_corner_count(dataset, 5) == 0);

  /* The dataset is unchanged by all of the above. */
  check_handmade(dataset);
}

static void test_empty_dataset(void) {
  vic_dataset* empty = NULL;
  vic_target_type type;
  double rate;
  CHECK_OK(vic_dataset_create(&empty));
  CHECK(empty != NULL);
  CHECK(vic_dataset_errmsg(empty) != NULL && vic_dataset_errmsg(empty)[0] == '\0');
  CHECK(vic_dataset_imu_count(empty) == 0 && vic_dataset_camera_count(empty) == 0);
  CHECK_STATUS(vic_dataset_get_target(empty, &type, NULL, NULL, NULL, NULL, NULL), VIC_ERROR_INVALID_ARGUMENT);
  CHECK(contains(vic_dataset_errmsg(empty), "target"));
  CHECK_STATUS(vic_dataset_get_imu_noise(empty, NULL, NULL, NULL, NULL, &rate), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_dataset_add_frame(empty, 0, 1, 1, frame_ids[0], frame_uv[0], frame_p[0]),
               VIC_ERROR_INVALID_ARGUMENT);
  /* Nothing the layout could hold: writing it is refused before anything is written. */
  CHECK_STATUS(vic_dataset_write(empty, tmp_path("empty_dataset")), VIC_ERROR_BAD_INPUT);
  /* A checkerboard reads back with border_bits 0; a second camera is appended, then replaced. */
  {
    int rows, cols, border = 7;
    double row_spacing, col_spacing;
    vic_camera_model model;
    const char* name = NULL;
    CHECK_OK(vic_dataset_set_target_checkerboard(empty, 6, 7, 0.04, 0.05));
    CHECK_OK(vic_dataset_get_target(empty, &type, &rows, &cols, &row_spacing, &col_spacing, &border));
    CHECK(type == VIC_TARGET_CHECKERBOARD && rows == 6 && cols == 7 && border == 0);
    CHECK(row_spacing == 0.04 && col_spacing == 0.05);
    CHECK_OK(vic_dataset_set_camera(empty, 0, NULL, VIC_CAMERA_PINHOLE, cam_params, 4, 640, 480));
    CHECK_OK(vic_dataset_set_camera(empty, 1, NULL, VIC_CAMERA_PINHOLE, cam_params, 4, 640, 480));
    CHECK(vic_dataset_camera_count(empty) == 2);
    CHECK_OK(vic_dataset_get_camera(empty, 1, &name, &model, NULL, NULL, NULL, NULL));
    CHECK(name != NULL && strcmp(name, "cam1") == 0 && model == VIC_CAMERA_PINHOLE);
    CHECK_OK(vic_dataset_set_camera(empty, 1, "cam1", VIC_CAMERA_PINHOLE_RADTAN, cam_params, 8, 752, 480));
    CHECK(vic_dataset_camera_count(empty) == 2);
    CHECK_OK(vic_dataset_get_camera(empty, 1, NULL, &model, NULL, NULL, NULL, NULL));
    CHECK(model == VIC_CAMERA_PINHOLE_RADTAN);
  }
  vic_dataset_destroy(empty);
}

static void test_handmade_dataset(void) {
  vic_dataset* dataset = NULL;
  vic_dataset* loaded = NULL;
  FILE* plain;
  char bad_folder[1300];

  make_handmade_data();
  CHECK_OK(vic_dataset_create(&dataset));
  if (dataset == NULL) return;
  fill_handmade(dataset);
  check_handmade(dataset);
  test_dataset_errors(dataset);

  /* Written as a folder and loaded again: the same dataset, exactly. */
  CHECK_OK(vic_dataset_write(dataset, tmp_path("handmade")));
  CHECK_OK(vic_dataset_load(tmp_path("handmade"), NULL, NULL, NULL, &loaded));
  if (loaded != NULL) {
    check_handmade(loaded);
    vic_dataset_destroy(loaded);
    loaded = NULL;
  }
  /* With explicit Kalibr files (the folder's own, named). */
  CHECK_OK(vic_dataset_load(tmp_path("handmade"), tmp_path("handmade/camchain.yaml"),
                            tmp_path("handmade/imu.yaml"), tmp_path("handmade/target.yaml"), &loaded));
  if (loaded != NULL) check_handmade(loaded);
  vic_dataset_destroy(loaded);
  loaded = NULL;

  /* Write errors: NULL folder; a folder below a regular file. */
  CHECK_STATUS(vic_dataset_write(dataset, NULL), VIC_ERROR_INVALID_ARGUMENT);
  plain = fopen(tmp_path("plain_file"), "w");
  CHECK(plain != NULL);
  if (plain != NULL) fclose(plain);
  sprintf(bad_folder, "%s/below", tmp_path("plain_file"));
  CHECK_STATUS(vic_dataset_write(dataset, bad_folder), VIC_ERROR_IO);

  /* Load errors: a missing folder (the message names it), a missing override, NULL arguments. */
  loaded = (vic_dataset*)&failures; /* must be reset to NULL */
  CHECK_STATUS(vic_dataset_load(tmp_path("no_such_dataset"), NULL, NULL, NULL, &loaded), VIC_ERROR_BAD_INPUT);
  CHECK(loaded == NULL);
  CHECK(contains(vic_last_errmsg(), tmp_path("no_such_dataset")));
  CHECK_STATUS(vic_dataset_load(tmp_path("handmade"), tmp_path("no_such_camchain.yaml"), NULL, NULL, &loaded),
               VIC_ERROR_BAD_INPUT);
  CHECK(loaded == NULL);
  CHECK(contains(vic_last_errmsg(), "no_such_camchain.yaml"));
  CHECK_STATUS(vic_dataset_load(NULL, NULL, NULL, NULL, &loaded), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_dataset_load(tmp_path("handmade"), NULL, NULL, NULL, NULL), VIC_ERROR_INVALID_ARGUMENT);

  vic_dataset_destroy(dataset);
}

/* ------------------------------------------------------------------------------------------------ */
/* Simulation and results                                                                           */

/* EuRoC MAV cam0's published T_BS (= T_imu_cam), row-major. */
static const double euroc_T_imu_cam[16] = {
    0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975,
    0.999557249008, 0.0149672133247, 0.025715529948, -0.064676986768,
    -0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949,
    0.0, 0.0, 0.0, 1.0};

/* Checks that T is a rigid transform: orthonormal rotation with det +1, last row (0 0 0 1). */
static void check_rigid(const double T[16]) {
  int i, j, k;
  double det;
  for (i = 0; i < 3; ++i) {
    for (j = 0; j < 3; ++j) {
      double dot = 0.0;
      for (k = 0; k < 3; ++k) dot += T[4 * k + i] * T[4 * k + j];
      CHECK(fabs(dot - (i == j ? 1.0 : 0.0)) < 1e-9);
    }
  }
  det = T[0] * (T[5] * T[10] - T[6] * T[9]) - T[1] * (T[4] * T[10] - T[6] * T[8]) +
        T[2] * (T[4] * T[9] - T[5] * T[8]);
  CHECK(fabs(det - 1.0) < 1e-9);
  CHECK(T[12] == 0.0 && T[13] == 0.0 && T[14] == 0.0 && T[15] == 1.0);
}

static void check_result_errors(const vic_result* result) {
  double T[16], value = 0.0, cov[36], m[9], v[3];
  int has = 0;
  /* NULL result. */
  CHECK(vic_result_backend(NULL) == NULL);
  CHECK(contains(vic_last_errmsg(), "NULL"));
  CHECK(vic_result_imu_model(NULL) == NULL);
  CHECK(vic_result_converged(NULL) == 0);
  CHECK(vic_result_iterations(NULL) == 0);
  CHECK(vic_result_runtime_s(NULL) == 0.0);
  CHECK(vic_result_camera_count(NULL) == 0);
  CHECK(vic_result_json(NULL) == NULL);
  CHECK(vic_result_errmsg(NULL) != NULL);
  CHECK_STATUS(vic_result_T_cam_imu(NULL, 0, T), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_result_timeshift(NULL, 0, &value), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_result_line_delay(NULL, 0, &has, &value), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_result_sigmas(NULL, 0, v, v, &value), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_result_extrinsic_covariance(NULL, 0, cov), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_result_imu_matrix(NULL, VIC_MATRIX_GYRO_SCALE_MISALIGNMENT, m), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_result_vector3(NULL, VIC_VECTOR_GYRO_BIAS, v), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_result_residuals(NULL, &value, &value), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_result_write_json(NULL, tmp_path("never.json")), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_result_write_yaml(NULL, tmp_path("never.yaml")), VIC_ERROR_INVALID_ARGUMENT);
  vic_result_destroy(NULL);

  /* Camera out of range, NULL outputs, unknown enum values. */
  CHECK_STATUS(vic_result_T_cam_imu(result, 1, T), VIC_ERROR_INVALID_ARGUMENT);
  CHECK(contains(vic_result_errmsg(result), "camera 1"));
  CHECK(strcmp(vic_result_errmsg(result), vic_last_errmsg()) == 0);
  CHECK_STATUS(vic_result_timeshift(result, 1, &value), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_result_line_delay(result, 1, &has, &value), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_result_sigmas(result, 1, v, v, &value), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_result_extrinsic_covariance(result, 1, cov), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_result_T_cam_imu(result, 0, NULL), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_result_timeshift(result, 0, NULL), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_result_line_delay(result, 0, NULL, &value), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_result_line_delay(result, 0, &has, NULL), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_result_extrinsic_covariance(result, 0, NULL), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_result_imu_matrix(result, VIC_MATRIX_GYRO_SCALE_MISALIGNMENT, NULL), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_result_imu_matrix(result, (vic_imu_matrix)3, m), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_result_vector3(result, VIC_VECTOR_GYRO_BIAS, NULL), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_result_vector3(result, (vic_result_vector)3, v), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_result_write_json(result, NULL), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_result_write_yaml(result, ""), VIC_ERROR_INVALID_ARGUMENT);
}

/* The ground truth of a simulation: what the configuration set, in every getter. */
static void check_truth(const vic_result* truth, double timeshift, const double S_g_00, int check_euroc) {
  double T[16], value = -1.0, cov[36], m[9], v[3], rot[3], trans[3], rms, cost;
  int has = -1, i, j, k;
  const char* json;
  char* file_text;

  CHECK(truth != NULL);
  if (truth == NULL) return;
  CHECK(strcmp(vic_result_backend(truth), "truth") == 0);
  CHECK(vic_result_imu_model(truth) != NULL);
  CHECK(vic_result_converged(truth) == 0 || vic_result_converged(truth) == 1);
  CHECK(vic_result_iterations(truth) >= 0);
  CHECK(vic_result_runtime_s(truth) >= 0.0);
  CHECK(vic_result_camera_count(truth) == 1);

  CHECK_OK(vic_result_T_cam_imu(truth, 0, T));
  check_rigid(T);
  if (check_euroc) {
    /* T_cam_imu = inv(T_imu_cam): R_cam_imu = R_imu_cam^T, t_cam_imu = -R_imu_cam^T t_imu_cam. */
    for (i = 0; i < 3; ++i) {
      double t = 0.0;
      for (j = 0; j < 3; ++j) {
        CHECK(fabs(T[4 * i + j] - euroc_T_imu_cam[4 * j + i]) < 1e-6);
        t -= euroc_T_imu_cam[4 * j + i] * euroc_T_imu_cam[4 * j + 3];
      }
      CHECK(fabs(T[4 * i + 3] - t) < 1e-6);
    }
  }
  CHECK_OK(vic_result_timeshift(truth, 0, &value));
  CHECK(value == timeshift);
  CHECK_OK(vic_result_line_delay(truth, 0, &has, &value));
  CHECK(has == 0 || has == 1);
  if (has == 1) CHECK(isfinite(value));
  CHECK_OK(vic_result_sigmas(truth, 0, rot, trans, &value));
  for (k = 0; k < 3; ++k) CHECK(rot[k] >= 0.0 && trans[k] >= 0.0);
  CHECK(value >= 0.0);
  CHECK_OK(vic_result_sigmas(truth, 0, NULL, NULL, NULL));
  CHECK_OK(vic_result_extrinsic_covariance(truth, 0, cov));
  for (i = 0; i < 6; ++i) {
    for (j = 0; j < 6; ++j) CHECK(cov[6 * i + j] == cov[6 * j + i]);
  }
  CHECK_OK(vic_result_imu_matrix(truth, VIC_MATRIX_GYRO_SCALE_MISALIGNMENT, m));
  CHECK(m[0] == S_g_00);
  CHECK(m[1] == 0.0 && m[2] == 0.0 && m[5] == 0.0); /* S_g lower triangular */
  CHECK_OK(vic_result_imu_matrix(truth, VIC_MATRIX_GYRO_G_SENSITIVITY, m));
  for (k = 0; k < 9; ++k) CHECK(isfinite(m[k]));
  CHECK_OK(vic_result_imu_matrix(truth, VIC_MATRIX_ACCEL_SCALE_MISALIGNMENT, m));
  CHECK(fabs(m[0] - 1.0) < 0.1 && fabs(m[4] - 1.0) < 0.1 && fabs(m[8] - 1.0) < 0.1);
  CHECK_OK(vic_result_vector3(truth, VIC_VECTOR_GRAVITY_TARGET, v));
  CHECK(fabs(sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) - 9.81) < 1e-9);
  CHECK_OK(vic_result_vector3(truth, VIC_VECTOR_GYRO_BIAS, v));
  CHECK(fabs(v[0]) < 0.1 && fabs(v[1]) < 0.1 && fabs(v[2]) < 0.1);
  CHECK_OK(vic_result_vector3(truth, VIC_VECTOR_ACCEL_BIAS, v));
  CHECK(fabs(v[0]) < 1.0 && fabs(v[1]) < 1.0 && fabs(v[2]) < 1.0);
  CHECK_OK(vic_result_residuals(truth, &rms, &cost));
  CHECK(rms >= 0.0 && cost >= 0.0);
  CHECK_OK(vic_result_residuals(truth, NULL, NULL));

  json = vic_result_json(truth);
  CHECK(json != NULL);
  if (json != NULL) {
    size_t n = strlen(json);
    CHECK(n > 100);
    CHECK(json[0] == '{' && json[n - 1] == '}');
    CHECK(contains(json, "\"T_cam_imu\"") && contains(json, "\"backend\"") && contains(json, "\"truth\""));
    CHECK(contains(json, "\"timeshift_cam_imu\"") && contains(json, "\"gravity_target\""));
    CHECK(contains(json, "\"vic_version\""));
    CHECK(vic_result_json(truth) == json); /* cached: the same string */
  }
  CHECK_OK(vic_result_write_json(truth, tmp_path("results/truth.json")));
  file_text = read_file(tmp_path("results/truth.json"));
  CHECK(file_text != NULL && json != NULL && strncmp(file_text, json, strlen(json)) == 0);
  free(file_text);
  CHECK_OK(vic_result_write_yaml(truth, tmp_path("results/truth.yaml")));
  file_text = read_file(tmp_path("results/truth.yaml"));
  CHECK(file_text != NULL && contains(file_text, "T_cam_imu"));
  free(file_text);
  {
    char bad_path[1300];
    sprintf(bad_path, "%s/below.json", tmp_path("plain_file"));
    CHECK_STATUS(vic_result_write_json(truth, bad_path), VIC_ERROR_IO);
    CHECK(contains(vic_result_errmsg(truth), "plain_file"));
  }
  check_result_errors(truth);
}

static void test_simulate_defaults(vic_dataset** dataset_out) {
  vic_dataset* dataset = NULL;
  vic_result* truth = NULL;
  size_t n_points = 0;
  int64_t t0, t1;
  CHECK_OK(vic_simulate(NULL, NULL, NULL, &dataset, &truth));
  CHECK(dataset != NULL && truth != NULL);
  if (dataset == NULL || truth == NULL) return;
  /* Defaults of the conventions: 20 s, 200 Hz IMU, 20 Hz camera, a 6x6 AprilGrid. */
  CHECK(vic_dataset_imu_count(dataset) >= 3990 && vic_dataset_imu_count(dataset) <= 4010);
  CHECK_OK(vic_dataset_get_imu(dataset, 0, 1, &t0, NULL, NULL));
  CHECK_OK(vic_dataset_get_imu(dataset, 1, 1, &t1, NULL, NULL));
  CHECK(t1 - t0 == 5000000);
  CHECK(vic_dataset_camera_count(dataset) == 1);
  CHECK(vic_dataset_frame_count(dataset, 0) > 100 && vic_dataset_frame_count(dataset, 0) <= 401);
  CHECK_OK(vic_dataset_get_frame(dataset, 0, 0, NULL, &n_points));
  CHECK(n_points > 0 && n_points <= 144);
  {
    vic_target_type type;
    int rows, cols;
    CHECK_OK(vic_dataset_get_target(dataset, &type, &rows, &cols, NULL, NULL, NULL));
    CHECK(type == VIC_TARGET_APRILGRID && rows == 6 && cols == 6);
  }
  check_truth(truth, 0.0, 1.0, 1);
  vic_result_destroy(truth);
  *dataset_out = dataset;

  /* Either output may be omitted. */
  CHECK_OK(vic_simulate("duration_s: 2\n", "short", NULL, NULL, NULL));
}

static void test_simulate_config(void) {
  const char* config =
      "seed: 7\n"
      "duration_s: 4\n"
      "imu_rate_hz: 100\n"
      "camera_rate_hz: 10\n"
      "timeshift_cam_imu: 0.005\n"
      "noise_free: true\n";
  vic_dataset* dataset = NULL;
  vic_dataset* loaded = NULL;
  vic_result* truth = NULL;
  char* truth_text;
  size_t f;
  CHECK_OK(vic_simulate(config, "small.yaml", tmp_path("sim_small"), &dataset, &truth));
  if (dataset == NULL || truth == NULL) {
    vic_dataset_destroy(dataset);
    vic_result_destroy(truth);
    return;
  }
  CHECK(vic_dataset_imu_count(dataset) >= 399 && vic_dataset_imu_count(dataset) <= 401);
  CHECK(vic_dataset_frame_count(dataset, 0) > 10 && vic_dataset_frame_count(dataset, 0) <= 41);
  check_truth(truth, 0.005, 1.0, 1);
  truth_text = read_file(tmp_path("sim_small/truth.yaml"));
  CHECK(truth_text != NULL && contains(truth_text, "T_cam_imu") && contains(truth_text, "timeshift_cam_imu"));
  free(truth_text);

  /* The written folder loads back as the dataset simulated in memory. */
  CHECK_OK(vic_dataset_load(tmp_path("sim_small"), NULL, NULL, NULL, &loaded));
  if (loaded != NULL) {
    CHECK(vic_dataset_imu_count(loaded) == vic_dataset_imu_count(dataset));
    CHECK(vic_dataset_frame_count(loaded, 0) == vic_dataset_frame_count(dataset, 0));
    CHECK(vic_dataset_corner_count(loaded, 0) == vic_dataset_corner_count(dataset, 0));
    for (f = 0; f < vic_dataset_frame_count(dataset, 0); ++f) {
      int64_t ta = 0, tb = 0;
      size_t na = 0, nb = 0;
      CHECK_OK(vic_dataset_get_frame(dataset, 0, f, &ta, &na));
      CHECK_OK(vic_dataset_get_frame(loaded, 0, f, &tb, &nb));
      CHECK(ta == tb && na == nb);
    }
    vic_dataset_destroy(loaded);
  }

  /* Same seed, same output, bit for bit. */
  {
    vic_dataset* again = NULL;
    size_t n = vic_dataset_imu_count(dataset);
    double* a = (double*)malloc(n * 6 * sizeof(double));
    CHECK_OK(vic_simulate(config, "small.yaml", NULL, &again, NULL));
    if (a != NULL && again != NULL && vic_dataset_imu_count(again) == n) {
      CHECK_OK(vic_dataset_get_imu(dataset, 0, n, NULL, a, a + 3 * n));
      {
        double* b = (double*)malloc(n * 6 * sizeof(double));
        if (b != NULL) {
          CHECK_OK(vic_dataset_get_imu(again, 0, n, NULL, b, b + 3 * n));
          CHECK(memcmp(a, b, n * 6 * sizeof(double)) == 0);
          free(b);
        }
      }
    } else {
      CHECK(0);
    }
    free(a);
    vic_dataset_destroy(again);
  }
  vic_dataset_destroy(dataset);
  vic_result_destroy(truth);
}

/* Bad configurations: BAD_INPUT naming the configuration and line; outputs NULL. */
static void test_simulate_errors(void) {
  vic_dataset* dataset = (vic_dataset*)&failures;
  vic_result* truth = (vic_result*)&checks;
  CHECK_STATUS(vic_simulate("seed: 1\nduration_s: -3\n", "bad.yaml", NULL, &dataset, &truth), VIC_ERROR_BAD_INPUT);
  CHECK(dataset == NULL && truth == NULL);
  CHECK(contains(vic_last_errmsg(), "bad.yaml:"));
  CHECK(contains(vic_last_errmsg(), "duration_s"));
  CHECK_STATUS(vic_simulate("seed: 1\nno_such_key: 3\n", "unknown.yaml", NULL, NULL, NULL), VIC_ERROR_BAD_INPUT);
  CHECK(contains(vic_last_errmsg(), "unknown.yaml:2:"));
  CHECK_STATUS(vic_simulate("seed: [1\n", "broken.yaml", NULL, NULL, NULL), VIC_ERROR_BAD_INPUT);
  CHECK(contains(vic_last_errmsg(), "broken.yaml:"));
  CHECK_STATUS(vic_simulate(NULL, NULL, "", NULL, NULL), VIC_ERROR_INVALID_ARGUMENT);
  {
    char bad_dir[1300];
    sprintf(bad_dir, "%s/below", tmp_path("plain_file"));
    CHECK_STATUS(vic_simulate("duration_s: 2\n", NULL, bad_dir, NULL, NULL), VIC_ERROR_IO);
  }
}

/* ------------------------------------------------------------------------------------------------ */
/* Calibrator                                                                                       */

static void test_calibrator(const vic_dataset* dataset) {
  vic_calibrator* calibrator = NULL;
  vic_result* result = NULL;
  int64_t value = -1;
  vic_status status;

  CHECK_STATUS(vic_calibrator_create(VIC_BACKEND_BATCH_ML, NULL), VIC_ERROR_INVALID_ARGUMENT);
  calibrator = (vic_calibrator*)&failures;
  CHECK_STATUS(vic_calibrator_create((vic_backend)7, &calibrator), VIC_ERROR_INVALID_ARGUMENT);
  CHECK(calibrator == NULL);
  CHECK(contains(vic_last_errmsg(), "backend"));
  CHECK(vic_calibrator_errmsg(NULL) != NULL);
  vic_calibrator_destroy(NULL);
  CHECK_STATUS(vic_calibrator_set_int(NULL, VIC_OPT_VERBOSE, 0), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_calibrator_set_double(NULL, VIC_OPT_VERBOSE, 0.0), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_calibrator_get_int(NULL, VIC_OPT_VERBOSE, &value), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_calibrator_run(NULL, dataset, &result), VIC_ERROR_INVALID_ARGUMENT);

  CHECK_OK(vic_calibrator_create(VIC_BACKEND_EKF_PEM, &calibrator));
  CHECK(calibrator != NULL);
  if (calibrator == NULL) return;
  CHECK(vic_calibrator_errmsg(calibrator)[0] == '\0');

  /* Defaults of vic.h. */
  CHECK_OK(vic_calibrator_get_int(calibrator, VIC_OPT_IMU_MODEL, &value));
  CHECK(value == VIC_IMU_CALIBRATED);
  CHECK_OK(vic_calibrator_get_int(calibrator, VIC_OPT_ESTIMATE_TIMESHIFT, &value));
  CHECK(value == 1);
  CHECK_OK(vic_calibrator_get_int(calibrator, VIC_OPT_MAX_ITERATIONS, &value));
  CHECK(value == 50);
  CHECK_OK(vic_calibrator_get_int(calibrator, VIC_OPT_VERBOSE, &value));
  CHECK(value == 0);

  /* Set and read back; out-of-range values leave the option as it was. */
  CHECK_OK(vic_calibrator_set_int(calibrator, VIC_OPT_IMU_MODEL, VIC_IMU_SCALE_MISALIGNMENT_GSENS));
  CHECK_OK(vic_calibrator_get_int(calibrator, VIC_OPT_IMU_MODEL, &value));
  CHECK(value == VIC_IMU_SCALE_MISALIGNMENT_GSENS);
  CHECK_STATUS(vic_calibrator_set_int(calibrator, VIC_OPT_IMU_MODEL, 3), VIC_ERROR_INVALID_ARGUMENT);
  CHECK(contains(vic_calibrator_errmsg(calibrator), "VIC_OPT_IMU_MODEL"));
  CHECK_OK(vic_calibrator_get_int(calibrator, VIC_OPT_IMU_MODEL, &value));
  CHECK(value == VIC_IMU_SCALE_MISALIGNMENT_GSENS);
  CHECK_OK(vic_calibrator_set_int(calibrator, VIC_OPT_ESTIMATE_TIMESHIFT, 0));
  CHECK_OK(vic_calibrator_get_int(calibrator, VIC_OPT_ESTIMATE_TIMESHIFT, &value));
  CHECK(value == 0);
  CHECK_STATUS(vic_calibrator_set_int(calibrator, VIC_OPT_ESTIMATE_TIMESHIFT, 2), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_OK(vic_calibrator_set_int(calibrator, VIC_OPT_MAX_ITERATIONS, 7));
  CHECK_OK(vic_calibrator_get_int(calibrator, VIC_OPT_MAX_ITERATIONS, &value));
  CHECK(value == 7);
  CHECK_STATUS(vic_calibrator_set_int(calibrator, VIC_OPT_MAX_ITERATIONS, 0), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_calibrator_set_int(calibrator, VIC_OPT_MAX_ITERATIONS, (int64_t)1 << 40),
               VIC_ERROR_INVALID_ARGUMENT);
  CHECK_OK(vic_calibrator_set_int(calibrator, VIC_OPT_VERBOSE, 1));
  CHECK_OK(vic_calibrator_get_int(calibrator, VIC_OPT_VERBOSE, &value));
  CHECK(value == 1);
  CHECK_STATUS(vic_calibrator_set_int(calibrator, VIC_OPT_VERBOSE, -1), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_calibrator_set_int(calibrator, (vic_option)99, 1), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_calibrator_get_int(calibrator, (vic_option)99, &value), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_calibrator_get_int(calibrator, VIC_OPT_VERBOSE, NULL), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_calibrator_set_double(calibrator, VIC_OPT_MAX_ITERATIONS, 3.0), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_calibrator_run(calibrator, NULL, &result), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_calibrator_run(calibrator, dataset, NULL), VIC_ERROR_INVALID_ARGUMENT);
  vic_calibrator_destroy(calibrator);

  /* A run on the default simulation: a result close to the truth, or a backend not built yet. */
  CHECK_OK(vic_calibrator_create(VIC_BACKEND_BATCH_ML, &calibrator));
  if (calibrator == NULL) return;
  result = (vic_result*)&failures;
  status = vic_calibrator_run(calibrator, dataset, &result);
  CHECK(status == VIC_OK || status == VIC_ERROR_NOT_IMPLEMENTED);
  if (status == VIC_OK) {
    /* Against EuRoC cam0's extrinsics, which the default simulation uses: the rotation angle of
     * R_true^T R_est, and the camera position p_imu_cam = -R^T t. */
    double T[16], trace = 0.0, angle, p_est[3], p_true[3], distance = 0.0;
    int i, j;
    CHECK(result != NULL);
    CHECK_OK(vic_result_T_cam_imu(result, 0, T));
    check_rigid(T);
    for (i = 0; i < 3; ++i) {
      p_est[i] = 0.0;
      p_true[i] = euroc_T_imu_cam[4 * i + 3];
      for (j = 0; j < 3; ++j) {
        trace += euroc_T_imu_cam[4 * i + j] * T[4 * j + i]; /* tr(R_imu_cam R_cam_imu_est) */
        p_est[i] -= T[4 * j + i] * T[4 * j + 3];
      }
    }
    angle = acos(fmin(1.0, fmax(-1.0, (trace - 1.0) / 2.0)));
    for (i = 0; i < 3; ++i) distance += (p_est[i] - p_true[i]) * (p_est[i] - p_true[i]);
    distance = sqrt(distance);
    printf("batch-ml on the default simulation: rotation error %.3g rad, position error %.3g m\n", angle, distance);
    CHECK(angle < 0.01);
    CHECK(distance < 0.02);
    CHECK(strcmp(vic_result_backend(result), "batch-ml") == 0);
    CHECK(vic_result_json(result) != NULL);
    vic_result_destroy(result);
  } else {
    CHECK(result == NULL);
    CHECK(contains(vic_calibrator_errmsg(calibrator), "batch-ml"));
    printf("note: vic_calibrator_run: %s\n", vic_calibrator_errmsg(calibrator));
  }
  vic_calibrator_destroy(calibrator);
}

int main(int argc, char** argv) {
  vic_dataset* simulated = NULL;
  if (argc != 2 || strlen(argv[1]) >= sizeof tmp_dir) {
    fprintf(stderr, "usage: %s TMP_DIR\n", argv[0]);
    return 2;
  }
  strcpy(tmp_dir, argv[1]);
  CHECK(vic_last_errmsg() != NULL && vic_last_errmsg()[0] == '\0');

  test_version_and_status();
  test_names();
  test_empty_dataset();
  test_handmade_dataset();
  test_simulate_defaults(&simulated);
  test_simulate_config();
  test_simulate_errors();
  if (simulated != NULL) test_calibrator(simulated);
  vic_dataset_destroy(simulated);

  printf("%d checks, %d failed\n", checks, failures);
  return failures == 0 ? 0 : 1;
}
