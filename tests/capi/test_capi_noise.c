/* The IMU noise identification of vic.h ("IMU noise identification"), exercised from C99: every
 * vic_noise_* function, its results against the white noise this program generates (independent
 * truth), and its error paths.
 * Usage: vic_capi_noise_test TMP_DIR (a scratch folder; created by the library's writers as needed). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vic/vic.h"

/* |value - truth| <= rel |truth|, printing both on failure. */
#define CHECK_REL(value, truth, rel)                                                           \
  do {                                                                                         \
    double v_ = (value), t_ = (truth);                                                         \
    ++checks;                                                                                  \
    if (!(fabs(v_ - t_) <= (rel) * fabs(t_))) {                                                \
      fprintf(stderr, "%s:%d: %s = %.6g, expected %.6g within %.0f %%\n", __FILE__, __LINE__,  \
              #value, v_, t_, 100.0 * (rel));                                                  \
      ++failures;                                                                              \
    }                                                                                          \
  } while (0)

#include "capi_test_util.h"

/* ------------------------------------------------------------------------------------------------ */
/* A static IMU: white noise of known density on a constant bias, gravity on z                       */
/* ------------------------------------------------------------------------------------------------ */

#define RATE_HZ 100.0
#define GYRO_DENSITY 1.6e-4  /* rad/s/sqrt(Hz) */
#define ACCEL_DENSITY 2.0e-3 /* m/s^2/sqrt(Hz) */
#define GRAVITY 9.81
#define PI 3.14159265358979323846

static uint64_t rng_state;

/* xorshift64* (Vigna 2016): 64 random bits. */
static uint64_t next_bits(void) {
  rng_state ^= rng_state >> 12;
  rng_state ^= rng_state << 25;
  rng_state ^= rng_state >> 27;
  return rng_state * UINT64_C(2685821657736338717);
}

/* Uniform in (0, 1): 53 bits, never 0. */
static double next_uniform(void) { return ((double)(next_bits() >> 11) + 0.5) / 9007199254740992.0; }

/* Standard normal by Box-Muller (one of the pair; simple and deterministic). */
static double next_normal(void) {
  const double u1 = next_uniform(), u2 = next_uniform();
  return sqrt(-2.0 * log(u1)) * cos(2.0 * PI * u2);
}

typedef struct imu_samples {
  size_t n;
  int64_t* t_ns;
  double* gyro;  /* n x 3 */
  double* accel; /* n x 3 */
} imu_samples;

/* n samples at RATE_HZ: discrete std = density sqrt(rate) (the conventions' IMU model). */
static imu_samples make_static(size_t n, uint64_t seed) {
  static const double gyro_bias[3] = {2e-3, -1e-3, 5e-4};
  static const double accel_mean[3] = {0.05, -0.03, GRAVITY};
  const double gyro_sigma = GYRO_DENSITY * sqrt(RATE_HZ);
  const double accel_sigma = ACCEL_DENSITY * sqrt(RATE_HZ);
  imu_samples s;
  size_t k;
  int i;
  s.n = n;
  s.t_ns = (int64_t*)malloc(n * sizeof *s.t_ns);
  s.gyro = (double*)malloc(3 * n * sizeof *s.gyro);
  s.accel = (double*)malloc(3 * n * sizeof *s.accel);
  if (s.t_ns == NULL || s.gyro == NULL || s.accel == NULL) {
    fprintf(stderr, "out of memory\n");
    exit(2);
  }
  rng_state = seed;
  for (k = 0; k < n; ++k) {
    s.t_ns[k] = INT64_C(1000000000) + (int64_t)k * (int64_t)(1e9 / RATE_HZ);
    for (i = 0; i < 3; ++i) {
      s.gyro[3 * k + (size_t)i] = gyro_bias[i] + gyro_sigma * next_normal();
      s.accel[3 * k + (size_t)i] = accel_mean[i] + accel_sigma * next_normal();
    }
  }
  return s;
}

static void free_samples(imu_samples* s) {
  free(s->t_ns);
  free(s->gyro);
  free(s->accel);
}

/* A new dataset holding the samples (NULL on failure, which is counted). */
static vic_dataset* dataset_of(const imu_samples* s) {
  vic_dataset* dataset = NULL;
  CHECK_OK(vic_dataset_create(&dataset));
  if (dataset == NULL) return NULL;
  CHECK_OK(vic_dataset_add_imu(dataset, s->n, s->t_ns, s->gyro, s->accel));
  return dataset;
}

/* Writes the dataset as a folder: the layout needs a camera, a pinhole one without frames here. */
static void write_folder(vic_dataset* dataset, const char* folder) {
  static const double pinhole[4] = {450.0, 450.0, 376.0, 240.0};
  CHECK_OK(vic_dataset_set_camera(dataset, 0, NULL, VIC_CAMERA_PINHOLE, pinhole, 4, 752, 480));
  CHECK_OK(vic_dataset_write(dataset, folder));
}

/* vic_noise_identify on the samples: the status, *result set. */
static vic_status identify_samples(const imu_samples* s, vic_noise_result** result) {
  vic_dataset* dataset = dataset_of(s);
  vic_status status;
  *result = NULL;
  if (dataset == NULL) return VIC_ERROR_INTERNAL;
  status = vic_noise_identify(dataset, result);
  vic_dataset_destroy(dataset);
  return status;
}

/* ------------------------------------------------------------------------------------------------ */

static void test_identify_arguments(void) {
  vic_noise_result* result = (vic_noise_result*)&result; /* any non-NULL value: must be reset */
  vic_dataset* empty = NULL;
  CHECK_STATUS(vic_noise_identify(NULL, &result), VIC_ERROR_INVALID_ARGUMENT);
  CHECK(result == NULL);
  CHECK(contains(vic_last_errmsg(), "vic_noise_identify"));
  CHECK_OK(vic_dataset_create(&empty));
  CHECK_STATUS(vic_noise_identify(empty, NULL), VIC_ERROR_INVALID_ARGUMENT);
  result = (vic_noise_result*)&result;
  CHECK_STATUS(vic_noise_identify(empty, &result), VIC_ERROR_BAD_INPUT); /* no samples */
  CHECK(result == NULL);
  CHECK(contains(vic_last_errmsg(), "too short"));
  vic_dataset_destroy(empty);

  result = (vic_noise_result*)&result;
  CHECK_STATUS(vic_noise_identify_path(NULL, &result), VIC_ERROR_INVALID_ARGUMENT);
  CHECK(result == NULL);
  CHECK_STATUS(vic_noise_identify_path("", &result), VIC_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(vic_noise_identify_path(tmp_path("missing"), NULL), VIC_ERROR_INVALID_ARGUMENT);
  result = (vic_noise_result*)&result;
  CHECK_STATUS(vic_noise_identify_path(tmp_path("no_such_recording.csv"), &result),
               VIC_ERROR_BAD_INPUT);
  CHECK(result == NULL);
  CHECK(contains(vic_last_errmsg(), tmp_path("no_such_recording.csv")));
  vic_noise_result_destroy(NULL);
  CHECK(vic_noise_result_errmsg(NULL) != NULL && vic_noise_result_errmsg(NULL)[0] != '\0');
}

static void test_rejected_recordings(void) {
  vic_noise_result* result = NULL;
  size_t k;

  { /* 5 s, 500 samples: too short */
    imu_samples s = make_static(500, 7);
    CHECK_STATUS(identify_samples(&s, &result), VIC_ERROR_BAD_INPUT);
    CHECK(result == NULL);
    CHECK(contains(vic_last_errmsg(), "too short"));
    free_samples(&s);
  }
  { /* 5 min with a 1 rad/s turn about z (gravity's axis: the accelerometer does not see it) for
       2 s in the middle: not static */
    imu_samples s = make_static(30000, 8);
    for (k = 15000; k < 15200; ++k) s.gyro[3 * k + 2] += 1.0;
    CHECK_STATUS(identify_samples(&s, &result), VIC_ERROR_NOT_OBSERVABLE);
    CHECK(result == NULL);
    CHECK(contains(vic_last_errmsg(), "not static"));
    free_samples(&s);
  }
  { /* accelerations in g instead of m/s^2 */
    imu_samples s = make_static(30000, 9);
    for (k = 0; k < 3 * s.n; ++k) s.accel[k] /= GRAVITY;
    CHECK_STATUS(identify_samples(&s, &result), VIC_ERROR_BAD_INPUT);
    CHECK(result == NULL);
    CHECK(contains(vic_last_errmsg(), "norm"));
    free_samples(&s);
  }
  { /* a dead gyroscope axis */
    imu_samples s = make_static(30000, 10);
    for (k = 0; k < s.n; ++k) s.gyro[3 * k + 1] = 0.25;
    CHECK_STATUS(identify_samples(&s, &result), VIC_ERROR_BAD_INPUT);
    CHECK(result == NULL);
    CHECK(contains(vic_last_errmsg(), "constant"));
    free_samples(&s);
  }
}

/* Every getter of a result identified from make_static(): values against the generated truth. */
static void test_result(const vic_noise_result* result) {
  const double truth_density[2] = {GYRO_DENSITY, ACCEL_DENSITY};
  double key_density[2], key_walk[2], rate = 0.0;
  size_t tau_count, i, n_warnings;
  int sensor, axis, worst;

  /* Kalibr keys: the worst axis of each triad; the generated density on every axis. */
  CHECK_OK(vic_noise_result_kalibr(result, &key_density[0], &key_walk[0], &key_density[1],
                                   &key_walk[1], &rate));
  CHECK_OK(vic_noise_result_kalibr(result, NULL, NULL, NULL, NULL, NULL));
  CHECK_STATUS(vic_noise_result_kalibr(NULL, &key_density[0], NULL, NULL, NULL, NULL),
               VIC_ERROR_INVALID_ARGUMENT);
  CHECK_REL(rate, RATE_HZ, 1e-6);
  CHECK_REL(key_density[0], GYRO_DENSITY, 0.10);
  CHECK_REL(key_density[1], ACCEL_DENSITY, 0.10);
  CHECK(key_walk[0] >= 0.0 && isfinite(key_walk[0]));
  CHECK(key_walk[1] >= 0.0 && isfinite(key_walk[1]));

  for (sensor = 0; sensor < 2; ++sensor) {
    const vic_noise_sensor s = (vic_noise_sensor)sensor;
    double max_density = 0.0;
    for (axis = 0; axis < 3; ++axis) {
      double value = -1.0, low = -1.0, high = -1.0;
      int p;
      CHECK_OK(vic_noise_result_axis(result, s, axis, VIC_NOISE_DENSITY, &value, &low, &high));
      CHECK_REL(value, truth_density[sensor], 0.10);
      /* 20 min of samples pin the density to a fraction of a percent */
      CHECK(low <= value && value <= high && high - low < 0.05 * value);
      if (value > max_density) max_density = value;
      CHECK_OK(vic_noise_result_axis(result, s, axis, VIC_NOISE_ALLAN_DENSITY, &value, &low, &high));
      CHECK_REL(value, truth_density[sensor], 0.10);
      CHECK(isnan(low) && isnan(high));
      CHECK_OK(vic_noise_result_axis(result, s, axis, VIC_NOISE_RANDOM_WALK, &value, &low, &high));
      CHECK(value >= 0.0 && low <= value && value <= high);
      for (p = VIC_NOISE_BIAS_INSTABILITY; p <= VIC_NOISE_ALLAN_RANDOM_WALK; ++p) {
        CHECK_OK(vic_noise_result_axis(result, s, axis, (vic_noise_parameter)p, &value, NULL, NULL));
        CHECK(isfinite(value) && value >= 0.0);
      }
    }
    CHECK_OK(vic_noise_result_worst_axis(result, s, VIC_NOISE_DENSITY, &worst));
    CHECK(worst >= 0 && worst <= 2);
    {
      double value = 0.0;
      CHECK_OK(vic_noise_result_axis(result, s, worst, VIC_NOISE_DENSITY, &value, NULL, NULL));
      CHECK(value == max_density && value == key_density[sensor]);
    }
    CHECK_OK(vic_noise_result_worst_axis(result, s, VIC_NOISE_RANDOM_WALK, &worst));
    CHECK(worst >= 0 && worst <= 2);
    {
      double value = 0.0, high = 0.0;
      CHECK_OK(vic_noise_result_axis(result, s, worst, VIC_NOISE_RANDOM_WALK, &value, NULL, &high));
      /* the key is the value, or the interval's upper bound when the walk is unresolved */
      CHECK(key_walk[sensor] == value || (value == 0.0 && key_walk[sensor] == high));
    }
  }

  /* axis / worst_axis: arguments out of range */
  {
    double value = 0.0;
    CHECK_STATUS(vic_noise_result_axis(NULL, VIC_NOISE_GYROSCOPE, 0, VIC_NOISE_DENSITY, &value, NULL, NULL),
                 VIC_ERROR_INVALID_ARGUMENT);
    CHECK_STATUS(vic_noise_result_axis(result, VIC_NOISE_GYROSCOPE, 0, VIC_NOISE_DENSITY, NULL, NULL, NULL),
                 VIC_ERROR_INVALID_ARGUMENT);
    CHECK(contains(vic_noise_result_errmsg(result), "vic_noise_result_axis"));
    CHECK_STATUS(vic_noise_result_axis(result, (vic_noise_sensor)2, 0, VIC_NOISE_DENSITY, &value, NULL, NULL),
                 VIC_ERROR_INVALID_ARGUMENT);
    CHECK(contains(vic_noise_result_errmsg(result), "sensor"));
    CHECK_STATUS(vic_noise_result_axis(result, (vic_noise_sensor)-1, 0, VIC_NOISE_DENSITY, &value, NULL, NULL),
                 VIC_ERROR_INVALID_ARGUMENT);
    CHECK_STATUS(vic_noise_result_axis(result, VIC_NOISE_ACCELEROMETER, -1, VIC_NOISE_DENSITY, &value, NULL, NULL),
                 VIC_ERROR_INVALID_ARGUMENT);
    CHECK_STATUS(vic_noise_result_axis(result, VIC_NOISE_ACCELEROMETER, 3, VIC_NOISE_DENSITY, &value, NULL, NULL),
                 VIC_ERROR_INVALID_ARGUMENT);
    CHECK(contains(vic_noise_result_errmsg(result), "axis 3"));
    CHECK_STATUS(vic_noise_result_axis(result, VIC_NOISE_GYROSCOPE, 0, (vic_noise_parameter)6, &value, NULL, NULL),
                 VIC_ERROR_INVALID_ARGUMENT);
    CHECK(contains(vic_noise_result_errmsg(result), "parameter"));
    CHECK_STATUS(vic_noise_result_axis(result, VIC_NOISE_GYROSCOPE, 0, (vic_noise_parameter)-1, &value, NULL, NULL),
                 VIC_ERROR_INVALID_ARGUMENT);

    CHECK_STATUS(vic_noise_result_worst_axis(NULL, VIC_NOISE_GYROSCOPE, VIC_NOISE_DENSITY, &worst),
                 VIC_ERROR_INVALID_ARGUMENT);
    CHECK_STATUS(vic_noise_result_worst_axis(result, VIC_NOISE_GYROSCOPE, VIC_NOISE_DENSITY, NULL),
                 VIC_ERROR_INVALID_ARGUMENT);
    CHECK_STATUS(vic_noise_result_worst_axis(result, (vic_noise_sensor)2, VIC_NOISE_DENSITY, &worst),
                 VIC_ERROR_INVALID_ARGUMENT);
    CHECK_STATUS(vic_noise_result_worst_axis(result, VIC_NOISE_GYROSCOPE, VIC_NOISE_BIAS_INSTABILITY, &worst),
                 VIC_ERROR_INVALID_ARGUMENT);
    CHECK_STATUS(vic_noise_result_worst_axis(result, VIC_NOISE_GYROSCOPE, (vic_noise_parameter)17, &worst),
                 VIC_ERROR_INVALID_ARGUMENT);
  }

  /* Allan curves: white noise has adev(tau) = N / sqrt(tau) (Nikolic 2016 Sec. V-B) */
  tau_count = vic_noise_result_tau_count(result);
  CHECK(vic_noise_result_tau_count(NULL) == 0);
  CHECK(tau_count >= 10);
  if (tau_count > 0) {
    double* tau = (double*)malloc(tau_count * sizeof(double));
    double* curves = (double*)malloc(5 * tau_count * sizeof(double));
    double *adev = curves, *low = curves + tau_count, *high = curves + 2 * tau_count;
    double *fit = curves + 3 * tau_count, *model = curves + 4 * tau_count;
    if (tau == NULL || curves == NULL) {
      fprintf(stderr, "out of memory\n");
      exit(2);
    }
    for (sensor = 0; sensor < 2; ++sensor) {
      for (axis = 0; axis < 3; ++axis) {
        CHECK_OK(vic_noise_result_allan(result, (vic_noise_sensor)sensor, axis, tau, adev, low, high,
                                        fit, model));
        CHECK_REL(tau[0], 1.0 / RATE_HZ, 1e-6);
        for (i = 0; i < tau_count; ++i) {
          if (i > 0) CHECK(tau[i] > tau[i - 1]);
          CHECK(low[i] <= adev[i] && adev[i] <= high[i]);
          CHECK(fit[i] > 0.0 && model[i] > 0.0);
          if (tau[i] <= 10.0) { /* many clusters: the estimate is tight */
            CHECK_REL(adev[i], truth_density[sensor] / sqrt(tau[i]), 0.10);
            CHECK_REL(model[i], truth_density[sensor] / sqrt(tau[i]), 0.10);
          }
        }
      }
    }
    CHECK_OK(vic_noise_result_allan(result, VIC_NOISE_GYROSCOPE, 0, NULL, NULL, NULL, NULL, NULL, NULL));
    CHECK_STATUS(vic_noise_result_allan(NULL, VIC_NOISE_GYROSCOPE, 0, tau, adev, NULL, NULL, NULL, NULL),
                 VIC_ERROR_INVALID_ARGUMENT);
    CHECK_STATUS(vic_noise_result_allan(result, (vic_noise_sensor)2, 0, tau, adev, NULL, NULL, NULL, NULL),
                 VIC_ERROR_INVALID_ARGUMENT);
    CHECK_STATUS(vic_noise_result_allan(result, VIC_NOISE_GYROSCOPE, 3, tau, adev, NULL, NULL, NULL, NULL),
                 VIC_ERROR_INVALID_ARGUMENT);
    CHECK_STATUS(vic_noise_result_allan(result, VIC_NOISE_GYROSCOPE, -1, tau, adev, NULL, NULL, NULL, NULL),
                 VIC_ERROR_INVALID_ARGUMENT);
    free(tau);
    free(curves);
  }

  /* Warnings: one non-empty line each; out of range is NULL with a message */
  n_warnings = vic_noise_result_warning_count(result);
  CHECK(vic_noise_result_warning_count(NULL) == 0);
  for (i = 0; i < n_warnings; ++i) {
    const char* warning = vic_noise_result_warning(result, i);
    CHECK(warning != NULL && warning[0] != '\0' && strchr(warning, '\n') == NULL);
  }
  CHECK(vic_noise_result_warning(result, n_warnings) == NULL);
  CHECK(contains(vic_noise_result_errmsg(result), "vic_noise_result_warning"));
  CHECK(vic_noise_result_warning(NULL, 0) == NULL);

  /* JSON and imu.yaml text */
  {
    static const char* keys[5] = {"gyroscope_noise_density", "gyroscope_random_walk",
                                  "accelerometer_noise_density", "accelerometer_random_walk",
                                  "update_rate"};
    const char* json = vic_noise_result_json(result);
    const char* yaml = vic_noise_result_imu_yaml(result);
    char* written;
    int k;
    CHECK(json != NULL && json[0] == '{');
    CHECK(vic_noise_result_json(result) == json); /* built once, owned by the result */
    CHECK(yaml != NULL && yaml[0] != '\0');
    CHECK(vic_noise_result_json(NULL) == NULL);
    CHECK(vic_noise_result_imu_yaml(NULL) == NULL);
    CHECK(contains(yaml, "rostopic"));
    for (k = 0; k < 5; ++k) {
      CHECK(contains(json, keys[k]));
      CHECK(contains(yaml, keys[k]));
    }

    CHECK_OK(vic_noise_result_write_imu_yaml(result, tmp_path("noise/imu.yaml")));
    written = read_file(tmp_path("noise/imu.yaml"));
    CHECK(written != NULL);
    for (k = 0; k < 5; ++k) {
      char line_start[64];
      sprintf(line_start, "\n%s:", keys[k]);
      CHECK(contains(written, line_start) ||
            (written != NULL && strncmp(written, line_start + 1, strlen(line_start + 1)) == 0));
    }
    free(written);
    CHECK_STATUS(vic_noise_result_write_imu_yaml(NULL, tmp_path("noise/x.yaml")), VIC_ERROR_INVALID_ARGUMENT);
    CHECK_STATUS(vic_noise_result_write_imu_yaml(result, NULL), VIC_ERROR_INVALID_ARGUMENT);
    CHECK_STATUS(vic_noise_result_write_imu_yaml(result, ""), VIC_ERROR_INVALID_ARGUMENT);
    /* a folder that is a file: cannot be written */
    CHECK_STATUS(vic_noise_result_write_imu_yaml(result, tmp_path("noise/imu.yaml/x.yaml")), VIC_ERROR_IO);
    CHECK(contains(vic_noise_result_errmsg(result), "imu.yaml"));
  }
}

static void test_identify_static(void) {
  imu_samples s = make_static(120000, 42); /* 20 min at 100 Hz */
  vic_dataset* dataset = dataset_of(&s);
  vic_noise_result* result = NULL;
  vic_noise_result* from_folder = NULL;
  vic_noise_result* from_csv = NULL;
  vic_noise_result* rejected = NULL;
  if (dataset == NULL) {
    free_samples(&s);
    return;
  }
  CHECK_OK(vic_noise_identify(dataset, &result));
  CHECK(result != NULL);
  if (result != NULL) {
    CHECK(vic_noise_result_errmsg(result) != NULL && vic_noise_result_errmsg(result)[0] == '\0');
    test_result(result);
  }

  /* The same samples through a dataset folder and its CSV: the same identification. */
  write_folder(dataset, tmp_path("static"));
  CHECK_OK(vic_noise_identify_path(tmp_path("static"), &from_folder));
  CHECK_OK(vic_noise_identify_path(tmp_path("static/mav0/imu0/data.csv"), &from_csv));
  if (result != NULL && from_folder != NULL && from_csv != NULL) {
    double a[5], b[5], c[5];
    int k;
    CHECK_OK(vic_noise_result_kalibr(result, &a[0], &a[1], &a[2], &a[3], &a[4]));
    CHECK_OK(vic_noise_result_kalibr(from_folder, &b[0], &b[1], &b[2], &b[3], &b[4]));
    CHECK_OK(vic_noise_result_kalibr(from_csv, &c[0], &c[1], &c[2], &c[3], &c[4]));
    for (k = 0; k < 5; ++k) {
      CHECK_REL(b[k], a[k], 1e-9);
      CHECK(b[k] == c[k]);
    }
  }
  /* A folder without mav0/imu0/data.csv (the dataset folder's mav0), and one whose data.csv has
     no samples. */
  CHECK_STATUS(vic_noise_identify_path(tmp_path("static/mav0"), &rejected), VIC_ERROR_BAD_INPUT);
  CHECK(rejected == NULL);
  CHECK(contains(vic_last_errmsg(), tmp_path("static/mav0")));
  {
    vic_dataset* empty = NULL;
    CHECK_OK(vic_dataset_create(&empty));
    if (empty != NULL) write_folder(empty, tmp_path("empty"));
    vic_dataset_destroy(empty);
    CHECK_STATUS(vic_noise_identify_path(tmp_path("empty"), &rejected), VIC_ERROR_BAD_INPUT);
    CHECK(rejected == NULL);
    CHECK(contains(vic_last_errmsg(), tmp_path("empty/mav0/imu0/data.csv")));
  }
  vic_noise_result_destroy(from_csv);
  vic_noise_result_destroy(from_folder);
  vic_noise_result_destroy(result);
  vic_dataset_destroy(dataset);
  free_samples(&s);
}

int main(int argc, char** argv) {
  if (argc != 2 || strlen(argv[1]) >= sizeof tmp_dir) {
    fprintf(stderr, "usage: %s TMP_DIR\n", argv[0]);
    return 2;
  }
  strcpy(tmp_dir, argv[1]);

  test_identify_arguments();
  test_rejected_recordings();
  test_identify_static();

  printf("%d checks, %d failed\n", checks, failures);
  return failures == 0 ? 0 : 1;
}
