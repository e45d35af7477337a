// The hidden-effect suite of `vic diagnose`: 20 s simulated datasets, each hiding one effect of the
// vocabulary at a realistic magnitude (a few of them two, some none). The diagnosis must name exactly
// the hidden effects (nothing on clean data) and its extended model must recover the hidden
// magnitude within 3 sigma. Truth: the simulator's configuration. A bias walk stronger than stated
// (bias_instability) is simulated with the walk densities x walk_factor while imu.yaml states the
// default ones.
//
// Under AddressSanitizer (the Debug sanitizer build) only a subset runs: a diagnosis is ~10 fits and
// the sanitized -O1 build is too slow for all of them; the Release build runs every case.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "diagnose/diagnose.hpp"
#include "sim/simulator.hpp"

namespace vic {
namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif

struct HiddenCase {
  std::string name;
  uint64_t seed;
  std::function<void(SimConfig*)> hide;
  std::vector<std::string> expected;  // in any order
  bool sanitized_subset = false;
  double walk_factor = 1.0;           // actual random-walk densities = stated x this
};

// gtest prints the case by its name (not its bytes).
void PrintTo(const HiddenCase& c, std::ostream* os) { *os << c.name; }

std::vector<std::string> names_of(const std::vector<Effect>& effects) {
  std::vector<std::string> out;
  for (Effect e : effects) out.emplace_back(effect_name(e));
  return out;
}

// The test of effect e in the selection step that added it.
const EffectTest* find_test(const Diagnosis& d, Effect e) {
  for (const SelectionStep& s : d.steps) {
    if (s.added != e) continue;
    for (const EffectTest& t : s.tests) {
      if (t.effect == e) return &t;
    }
  }
  return nullptr;
}

void expect_within_3_sigma(double estimate, double truth, double sigma, const char* what) {
  EXPECT_GT(sigma, 0.0) << what;
  EXPECT_LE(std::abs(estimate - truth), 3.0 * sigma) << what << ": estimate " << estimate << " truth " << truth
                                                     << " sigma " << sigma;
}

// The extended model's estimate of each hidden effect against the simulator's truth.
void expect_recovered(const Diagnosis& d, const SimOutput& sim, double walk_factor) {
  const SimConfig& c = sim.config;
  const CalibrationResult& r = d.extended_fit;
  const CameraCalibration& cam = r.cameras[0];
  for (Effect e : d.causes) {
    switch (e) {
      case Effect::kTimeshift:
        expect_within_3_sigma(cam.timeshift_cam_imu, c.timeshift_cam_imu, cam.sigma_timeshift_s, "timeshift");
        break;
      case Effect::kGyroScale:
        for (int i = 0; i < 3; ++i) expect_within_3_sigma(r.imu.S_g(i, i), c.S_g(i, i), r.sigma_S_g(i, i), "S_g diagonal");
        break;
      case Effect::kGyroMisalignment:
        for (auto [i, j] : {std::pair{1, 0}, {2, 0}, {2, 1}}) {
          expect_within_3_sigma(r.imu.S_g(i, j), c.S_g(i, j), r.sigma_S_g(i, j), "S_g lower triangle");
        }
        break;
      case Effect::kGyroGSensitivity:
        for (int i = 0; i < 9; ++i) {
          expect_within_3_sigma(r.imu.T_g(i / 3, i % 3), c.T_g(i / 3, i % 3), r.sigma_T_g(i / 3, i % 3), "T_g");
        }
        break;
      case Effect::kAccelScale:
        for (int i = 0; i < 3; ++i) expect_within_3_sigma(r.imu.S_a(i, i), c.S_a(i, i), r.sigma_S_a(i, i), "S_a diagonal");
        break;
      case Effect::kAccelMisalignment:
        for (int i = 0; i < 9; ++i) {
          if (i / 3 == i % 3) continue;
          expect_within_3_sigma(r.imu.S_a(i / 3, i % 3), c.S_a(i / 3, i % 3), r.sigma_S_a(i / 3, i % 3), "S_a off-diagonal");
        }
        break;
      case Effect::kRollingShutter:
        ASSERT_TRUE(cam.line_delay.has_value());
        expect_within_3_sigma(*cam.line_delay, c.line_delay, cam.sigma_line_delay, "line_delay");
        break;
      case Effect::kCameraIntrinsics: {
        const Eigen::VectorXd truth = sim_true_camera(c)->params();
        ASSERT_EQ(cam.sigma_camera_params.size(), truth.size());
        for (int i = 0; i < 4; ++i) {
          expect_within_3_sigma(cam.camera->params()(i), truth(i), cam.sigma_camera_params(i), "pinhole intrinsics");
        }
        break;
      }
      case Effect::kImuNoiseScale: {
        const EffectTest* t = find_test(d, e);
        ASSERT_NE(t, nullptr);
        expect_within_3_sigma(t->estimate(0), c.imu_noise_scale, t->sigma(0), "imu_noise_scale");
        break;
      }
      case Effect::kOutliers: {
        const EffectTest* t = find_test(d, e);
        ASSERT_NE(t, nullptr);
        expect_within_3_sigma(t->estimate(0), c.outlier_fraction, t->sigma(0), "outlier fraction");
        break;
      }
      case Effect::kBiasInstability: {
        const EffectTest* t = find_test(d, e);
        ASSERT_NE(t, nullptr);
        ASSERT_EQ(t->sigma.size(), 1);
        expect_within_3_sigma(t->estimate(0), walk_factor, t->sigma(0), "bias walk scale");
        break;
      }
    }
  }
}

class HiddenEffect : public ::testing::TestWithParam<HiddenCase> {};

TEST_P(HiddenEffect, NamesExactlyTheHiddenEffectsAndRecoversThem) {
  const HiddenCase& hc = GetParam();
  if (kSanitized && !hc.sanitized_subset) GTEST_SKIP() << "the Release build runs this case";
  SimConfig config;
  config.seed = hc.seed;
  hc.hide(&config);
  config.imu_noise.gyroscope_random_walk *= hc.walk_factor;
  config.imu_noise.accelerometer_random_walk *= hc.walk_factor;
  SimOutput sim = simulate(config);
  sim.dataset.imu_noise.gyroscope_random_walk /= hc.walk_factor;  // imu.yaml states the default walk
  sim.dataset.imu_noise.accelerometer_random_walk /= hc.walk_factor;
  DiagnosisOptions options;
  const Diagnosis d = diagnose(sim.dataset, options);

  std::vector<std::string> named = names_of(d.causes), expected = hc.expected;
  std::sort(named.begin(), named.end());
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(named, expected);
  EXPECT_EQ(d.consistent, hc.expected.empty());
  if (!hc.expected.empty()) {
    EXPECT_EQ(effect_name(d.causes.front()), std::string(effect_name(d.effects.front().effect)));
  }
  if (!hc.expected.empty() && hc.expected != std::vector<std::string>{"outliers"}) {
    // The extended model explains the held-out frames better than the base model (not for outliers
    // alone: the camera-only check removes gross errors for both models, so there is nothing to gain).
    // And its held-out likelihood (states integrated out) is higher. The normalised cost does not
    // rank noise models (a looser walk reweighs its rows), so for bias_instability alone only the
    // likelihood is compared.
    EXPECT_LT(d.gain.validation_neg2_log_likelihood_extended, d.gain.validation_neg2_log_likelihood_base);
    if (hc.expected != std::vector<std::string>{"bias_instability"}) {
      EXPECT_LT(d.gain.validation_cost_extended, d.gain.validation_cost_base);
    }
  }
  expect_recovered(d, sim, hc.walk_factor);
}

const std::vector<HiddenCase> kCases = {
    {"clean_1", 11, [](SimConfig*) {}, {}, true},
    {"clean_2", 12, [](SimConfig*) {}, {}},
    {"clean_3", 13, [](SimConfig*) {}, {}},
    {"timeshift", 21, [](SimConfig* c) { c->timeshift_cam_imu = 0.004; }, {"timeshift"}, true},
    {"gyro_scale", 22, [](SimConfig* c) { c->S_g(1, 1) = 1.008; }, {"gyro_scale"}},
    {"gyro_misalignment", 23, [](SimConfig* c) { c->S_g(2, 0) = 0.01; }, {"gyro_misalignment"}},
    {"gyro_g_sensitivity", 24, [](SimConfig* c) { c->T_g(0, 1) = 0.003; }, {"gyro_g_sensitivity"}},
    {"accel_scale", 25, [](SimConfig* c) { c->S_a(0, 0) = 1.008; }, {"accel_scale"}},
    {"accel_misalignment", 26, [](SimConfig* c) { c->S_a(0, 1) = 0.01; }, {"accel_misalignment"}},
    {"rolling_shutter", 27, [](SimConfig* c) { c->line_delay = 30e-6; }, {"rolling_shutter"}},
    {"camera_intrinsics", 28, [](SimConfig* c) { c->camchain_error.focal_scale = 1.007; }, {"camera_intrinsics"}},
    {"imu_noise_scale", 29, [](SimConfig* c) { c->imu_noise_scale = 3.5; }, {"imu_noise_scale"}},
    {"outliers", 31, [](SimConfig* c) { c->outlier_fraction = 0.025; }, {"outliers"}, true},
    {"bias_instability_5x", 32, [](SimConfig*) {}, {"bias_instability"}, false, 5.0},
    {"bias_instability_7x", 33, [](SimConfig*) {}, {"bias_instability"}, false, 7.0},
    {"bias_instability_10x", 34, [](SimConfig*) {}, {"bias_instability"}, false, 10.0},
    {"timeshift_and_gyro_scale", 41,
     [](SimConfig* c) {
       c->timeshift_cam_imu = -0.003;
       c->S_g(0, 0) = 0.993;
     },
     {"timeshift", "gyro_scale"}},
    {"rolling_shutter_and_imu_noise_scale", 42,
     [](SimConfig* c) {
       c->line_delay = 25e-6;
       c->imu_noise_scale = 3.0;
     },
     {"rolling_shutter", "imu_noise_scale"}},
    {"camera_intrinsics_and_outliers", 43,
     [](SimConfig* c) {
       c->camchain_error.focal_scale = 0.994;
       c->outlier_fraction = 0.02;
     },
     {"camera_intrinsics", "outliers"}},
};

INSTANTIATE_TEST_SUITE_P(Diagnose, HiddenEffect, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<HiddenCase>& info) { return info.param.name; });

}  // namespace
}  // namespace vic
