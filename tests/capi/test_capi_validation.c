/* The ekf-pem validation statistics of the C ABI (vic.h "ekf-pem validation"), from C99: a
 * simulated dataset (the simulator's model, so the innovations at the estimate are N(0, 1)),
 * calibrated with ekf-pem and with batch-ml (which has none). */
#include <math.h>

#include "capi_test_util.h"

static void test_ekf_validation(const vic_result* result) {
  int frames = -1, count = -1, lags = -1, initial_count = -1;
  double mean = NAN, variance = NAN, q = NAN, p = NAN, initial_variance = NAN;
  size_t b, bins = 0;
  double edges[64], expected[64], expected_sum = 0.0;
  int64_t counts[64], count_sum = 0;
  const char* json = vic_result_json(result);

  CHECK(vic_result_has_validation(result, VIC_VALIDATION_ESTIMATE) == 1);
  CHECK(vic_result_has_validation(result, VIC_VALIDATION_INITIAL_GUESS) == 1);
  CHECK(vic_result_has_validation(result, (vic_validation_point)7) == 0);
  CHECK_OK(vic_result_validation(result, VIC_VALIDATION_ESTIMATE, &frames, &count, &mean, &variance, &q, &lags, &p));
  CHECK_OK(vic_result_validation(result, VIC_VALIDATION_ESTIMATE, NULL, NULL, NULL, NULL, NULL, NULL, NULL));
  printf("validation: %d frames, %d innovations, mean %.4f, variance %.4f, Ljung-Box Q(%d) %.1f p %.3g\n", frames,
         count, mean, variance, lags, q, p);
  /* 30 % of a 10 s, 20 Hz recording, the simulator's model: near N(0, 1) (a sanity check of the
   * plumbing; tests/unit/test_ekf_pem.cpp tests the statistics themselves). */
  CHECK(frames > 40 && frames < 80);
  CHECK(count > 5000);
  CHECK(fabs(mean) < 0.1);
  CHECK(fabs(variance - 1.0) < 0.1);
  CHECK(lags == 20);
  CHECK(q >= 0.0);
  CHECK(p >= 0.0 && p <= 1.0);
  CHECK_OK(vic_result_validation(result, VIC_VALIDATION_INITIAL_GUESS, NULL, &initial_count, NULL, &initial_variance,
                                 NULL, NULL, NULL));
  CHECK(initial_count == count);
  CHECK(initial_variance > variance);

  /* The histogram: size query, too small a capacity, the copy. */
  CHECK_OK(vic_result_validation_histogram(result, VIC_VALIDATION_ESTIMATE, 0, NULL, NULL, NULL, &bins));
  CHECK(bins > 4 && bins < 64);
  CHECK_STATUS(vic_result_validation_histogram(result, VIC_VALIDATION_ESTIMATE, bins - 1, edges, NULL, NULL, NULL),
               VIC_ERROR_INVALID_ARGUMENT);
  CHECK(contains(vic_last_errmsg(), "capacity"));
  if (bins > 4 && bins < 64) {
    CHECK_OK(vic_result_validation_histogram(result, VIC_VALIDATION_ESTIMATE, bins, edges, counts, expected, NULL));
    CHECK(edges[0] == -4.0 && edges[bins] == 4.0);
    for (b = 0; b < bins; ++b) {
      CHECK(edges[b + 1] > edges[b]);
      count_sum += counts[b];
      expected_sum += expected[b];
    }
    /* Beyond +-4 sigma: N(0, 1) puts 6e-5 of the mass there. */
    CHECK(count_sum <= count && count_sum > count - count / 100);
    CHECK(fabs(expected_sum - count) < 1e-3 * count);
  }

  /* The JSON carries the same figures (doubles printed to round trip). */
  CHECK(contains(json, "\"validation\":"));
  {
    /* Keys are sorted: validation.initial_guess.variance, then validation.variance. */
    const char* key = json != NULL ? strstr(json, "\"variance\":") : NULL;
    const char* next = key;
    while (next != NULL) {
      key = next;
      next = strstr(key + 1, "\"variance\":");
    }
    CHECK(key != NULL);
    if (key != NULL) CHECK(strtod(key + strlen("\"variance\":"), NULL) == variance);
  }
  CHECK(contains(json, "\"ljung_box\":"));
  CHECK(contains(json, "\"initial_guess\":"));
  CHECK(contains(json, "\"expected_normal\":"));
}

static void test_no_validation(const vic_result* result) {
  double variance = -1.0;
  size_t bins = 99;
  CHECK(vic_result_has_validation(result, VIC_VALIDATION_ESTIMATE) == 0);
  CHECK(vic_result_has_validation(NULL, VIC_VALIDATION_ESTIMATE) == 0);
  CHECK_STATUS(vic_result_validation(result, VIC_VALIDATION_ESTIMATE, NULL, NULL, NULL, &variance, NULL, NULL, NULL),
               VIC_ERROR_INVALID_ARGUMENT);
  CHECK(variance == -1.0);
  CHECK(contains(vic_last_errmsg(), "no validation statistics"));
  CHECK_STATUS(vic_result_validation_histogram(result, VIC_VALIDATION_ESTIMATE, 0, NULL, NULL, NULL, &bins),
               VIC_ERROR_INVALID_ARGUMENT);
  CHECK(bins == 99);
  CHECK_STATUS(vic_result_validation(NULL, VIC_VALIDATION_ESTIMATE, NULL, NULL, NULL, NULL, NULL, NULL, NULL),
               VIC_ERROR_INVALID_ARGUMENT);
  CHECK(!contains(vic_result_json(result), "\"validation\":"));
}

int main(int argc, char** argv) {
  vic_dataset* dataset = NULL;
  vic_calibrator* calibrator = NULL;
  vic_result* result = NULL;
  if (argc != 2 || strlen(argv[1]) >= sizeof tmp_dir) {
    fprintf(stderr, "usage: %s TMP_DIR\n", argv[0]);
    return 2;
  }
  strcpy(tmp_dir, argv[1]);

  CHECK_OK(vic_simulate("seed: 9\nduration_s: 10\n", "validation", NULL, &dataset, NULL));
  if (dataset != NULL) {
    CHECK_OK(vic_calibrator_create(VIC_BACKEND_EKF_PEM, &calibrator));
    if (calibrator != NULL && vic_calibrator_run(calibrator, dataset, &result) == VIC_OK) {
      test_ekf_validation(result);
      CHECK_STATUS(vic_result_validation(result, (vic_validation_point)7, NULL, NULL, NULL, NULL, NULL, NULL, NULL),
                   VIC_ERROR_INVALID_ARGUMENT);
    } else {
      CHECK(0);
    }
    vic_result_destroy(result);
    vic_calibrator_destroy(calibrator);
    result = NULL;
    calibrator = NULL;
    CHECK_OK(vic_calibrator_create(VIC_BACKEND_BATCH_ML, &calibrator));
    if (calibrator != NULL && vic_calibrator_run(calibrator, dataset, &result) == VIC_OK) {
      test_no_validation(result);
    } else {
      CHECK(0);
    }
    vic_result_destroy(result);
    vic_calibrator_destroy(calibrator);
  }
  vic_dataset_destroy(dataset);

  printf("%d checks, %d failed\n", checks, failures);
  return failures == 0 ? 0 : 1;
}
