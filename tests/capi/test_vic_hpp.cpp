// vic.hpp over the shared library: the noise, detection, calibrator and result wrappers return what
// the C calls return and turn a failing status into vic::StatusError with that status.
// Usage: vic_hpp_test TMP_DIR
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "vic/vic.hpp"

namespace {

int failures = 0;
int checks = 0;

void check(bool ok, const char* what, int line) {
  ++checks;
  if (!ok) {
    std::fprintf(stderr, "test_vic_hpp.cpp:%d: CHECK failed: %s\n", line, what);
    ++failures;
  }
}
#define CHECK(cond) check((cond), #cond, __LINE__)

// Runs f and returns the status of the StatusError it throws (VIC_OK if none).
template <class F>
vic_status status_of(F&& f) {
  try {
    f();
  } catch (const vic::StatusError& e) {
    return e.status();
  }
  return VIC_OK;
}

void test_noise(const std::string& tmp) {
  // A missing file, and a recording shorter than 10 s: bad input.
  CHECK(status_of([&] { vic::NoiseResultHandle::identify_path(tmp + "/missing.csv"); }) == VIC_ERROR_BAD_INPUT);
  vic::Simulation sim = vic::simulate(std::string("duration_s: 3\n"), "short");
  CHECK(status_of([&] { vic::NoiseResultHandle::identify(sim.dataset); }) == VIC_ERROR_BAD_INPUT);
  const vic::NoiseResultHandle empty;
  CHECK(status_of([&] { empty.kalibr(); }) == VIC_ERROR_INVALID_ARGUMENT);
  CHECK(status_of([&] { empty.json(); }) == VIC_ERROR_INVALID_ARGUMENT);
  CHECK(empty.tau_count() == 0);

  // A unit at rest: white noise of known density around gravity, as IMU samples of a dataset.
  vic::DatasetHandle rest = vic::DatasetHandle::create();
  const size_t n = 200 * 60;
  std::vector<int64_t> t(n);
  std::vector<double> gyro(3 * n), accel(3 * n);
  unsigned state = 12345u;
  const auto uniform = [&state] {
    state = state * 1664525u + 1013904223u;
    return (static_cast<double>(state >> 8) + 0.5) / 16777216.0;
  };
  const auto gauss = [&] { return std::sqrt(-2.0 * std::log(uniform())) * std::cos(6.283185307179586 * uniform()); };
  const double gyro_density = 2e-4, accel_density = 2e-3, rate = 200.0;
  for (size_t i = 0; i < n; ++i) {
    t[i] = static_cast<int64_t>(i) * 5000000;
    for (int k = 0; k < 3; ++k) {
      gyro[3 * i + k] = gyro_density * std::sqrt(rate) * gauss();
      accel[3 * i + k] = (k == 2 ? 9.81 : 0.0) + accel_density * std::sqrt(rate) * gauss();
    }
  }
  rest.add_imu(t, gyro, accel);
  const vic::NoiseResultHandle noise = vic::NoiseResultHandle::identify(rest);
  const vic::KalibrImuNoise k = noise.kalibr();
  std::printf("noise at rest: gyro density %.4g (true %.4g), accel density %.4g (true %.4g), rate %.4g\n",
              k.gyroscope_noise_density, gyro_density, k.accelerometer_noise_density, accel_density, k.update_rate);
  CHECK(std::fabs(k.gyroscope_noise_density / gyro_density - 1.0) < 0.1);
  CHECK(std::fabs(k.accelerometer_noise_density / accel_density - 1.0) < 0.1);
  CHECK(std::fabs(k.update_rate - rate) < 1e-6);
  const vic::NoiseValue x = noise.axis(VIC_NOISE_GYROSCOPE, 0, VIC_NOISE_DENSITY);
  CHECK(x.ci95_low <= x.value && x.value <= x.ci95_high);
  const int worst = noise.worst_axis(VIC_NOISE_GYROSCOPE, VIC_NOISE_DENSITY);
  CHECK(worst >= 0 && worst < 3);
  CHECK(noise.axis(VIC_NOISE_GYROSCOPE, worst, VIC_NOISE_DENSITY).value == k.gyroscope_noise_density);
  CHECK(status_of([&] { noise.axis(VIC_NOISE_GYROSCOPE, 3, VIC_NOISE_DENSITY); }) == VIC_ERROR_INVALID_ARGUMENT);
  const vic::AllanCurves curves = noise.allan(VIC_NOISE_ACCELEROMETER, 2);
  CHECK(curves.tau.size() == noise.tau_count() && noise.tau_count() > 3);
  CHECK(curves.adev.size() == curves.tau.size() && curves.tau.front() < curves.tau.back());
  CHECK(noise.json().find("gyroscope_noise_density") != std::string::npos);
  CHECK(noise.imu_yaml().find("update_rate") != std::string::npos);
  noise.write_imu_yaml(tmp + "/imu.yaml");
  for (const std::string& warning : noise.warnings()) CHECK(!warning.empty());
}

void test_detect() {
  const vic::Simulation sim = vic::simulate(std::string("duration_s: 2\n"), "short");
  CHECK(vic::target_point_count(sim.dataset) == 144);  // 4 x 6 x 6 corners of the default AprilGrid
  const vic::CameraInfo camera = sim.dataset.camera(0);
  const std::vector<uint8_t> blank(static_cast<size_t>(camera.width) * camera.height, 128);
  const vic::FramePoints none = vic::detect_image(sim.dataset, 0, blank.data(), camera.width, camera.height,
                                                  static_cast<size_t>(camera.width));
  CHECK(none.point_ids.empty() && none.uv.empty() && none.p_target.empty());
  CHECK(status_of([&] { vic::detect_image(sim.dataset, 0, blank.data(), camera.width - 1, camera.height,
                                          static_cast<size_t>(camera.width)); }) == VIC_ERROR_BAD_INPUT ||
        status_of([&] { vic::detect_image(sim.dataset, 0, blank.data(), camera.width - 1, camera.height,
                                          static_cast<size_t>(camera.width)); }) == VIC_ERROR_INVALID_ARGUMENT);
  // An in-memory dataset has no image folder to detect in.
  vic::DatasetHandle copy = vic::simulate(std::string("duration_s: 2\n"), "short").dataset;
  CHECK(status_of([&] { vic::detect_dataset(copy, 0, true); }) != VIC_OK);
  const vic::DetectCounts counts;
  CHECK(counts[VIC_DETECT_IMAGES] == 0);
}

void test_calibrate() {
  vic::CalibratorHandle calibrator = vic::CalibratorHandle::create(VIC_BACKEND_BATCH_ML);
  calibrator.set_pixel_sigma_px(0.5);
  CHECK(calibrator.get_double(VIC_OPT_PIXEL_SIGMA_PX) == 0.5);
  CHECK(status_of([&] { calibrator.set_pixel_sigma_px(-1.0); }) == VIC_ERROR_INVALID_ARGUMENT);
  calibrator.fix_group("gyro_g_sensitivity");
  CHECK(calibrator.group_fixed("gyro_g_sensitivity"));
  calibrator.free_group("gyro_g_sensitivity");
  CHECK(!calibrator.group_fixed("gyro_g_sensitivity"));
  CHECK(status_of([&] { calibrator.fix_group("no_such_group"); }) == VIC_ERROR_INVALID_ARGUMENT);
  calibrator.set_initial_timeshift(0.001);
  calibrator.set_initial_timeshift(std::nullopt);
  calibrator.set_initial_T_cam_imu(vic::Matrix4{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1});
  calibrator.set_initial_T_cam_imu(std::nullopt);
  CHECK(status_of([&] { calibrator.set_initial_T_cam_imu(vic::Matrix4{}); }) == VIC_ERROR_BAD_INPUT);
  CHECK(vic::parameter_group_names().size() == vic_parameter_group_count());
  CHECK(vic::gate_names().size() == 8);
  CHECK(status_of([] { vic::validate_gate("max_sigma_rotation_rad", -1.0); }) == VIC_ERROR_INVALID_ARGUMENT);

  vic::Simulation sim = vic::simulate(std::string("seed: 3\n"), "default");
  vic::ResultHandle result = calibrator.run(sim.dataset);
  CHECK(result.pixel_sigma_px() == 0.5);
  CHECK(result.frames_used() + result.frames_dropped() == static_cast<int>(sim.dataset.frame_count(0)));
  const vic::ImuResiduals imu = result.imu_residuals();
  CHECK(imu.gyro_rms_rad_s > 0.0 && imu.accel_rms_m_s2 > 0.0);
  const std::vector<vic::GroupReport> groups = result.observability();
  CHECK(groups.size() == vic_parameter_group_count());
  for (const vic::GroupReport& g : groups) CHECK(!g.estimated || (g.observable && g.missing_motion.empty()));
  const vic::ParameterCovariance cov = result.parameter_covariance();
  CHECK(cov.covariance.size() == cov.names.size() * cov.names.size() && !cov.names.empty());
  const vic::GateOutcome outcome = result.check_gate("max_reprojection_rms_px", 100.0);
  CHECK(outcome.passed && outcome.actual == result.reprojection_rms_px());
  CHECK(result.json().find("\"gates\"") != std::string::npos);
  CHECK(status_of([&] { result.check_gate("nope", 1.0); }) == VIC_ERROR_INVALID_ARGUMENT);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s TMP_DIR\n", argv[0]);
    return 2;
  }
  try {
    test_noise(argv[1]);
    test_detect();
    test_calibrate();
  } catch (const vic::StatusError& e) {
    std::fprintf(stderr, "unexpected vic::StatusError (%s): %s\n", vic_status_string(e.status()), e.what());
    ++failures;
  }
  std::printf("%d checks, %d failed\n", checks, failures);
  return failures == 0 ? 0 : 1;
}
