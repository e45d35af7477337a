// The result JSON of conventions.md "Calibration result": its keys, its layout, exact round trips
// through JSON text and YAML text, and the checks of result_from_json.
#include <gtest/gtest.h>

#include <yaml-cpp/yaml.h>

#include <set>

#include "io/result_json.hpp"
#include "test_io_util.hpp"
#include "vic/vic_version.h"

namespace vic::test {
namespace {

using nlohmann::json;

// The keys of the example object in /work/shared/conventions.md, "Calibration result".
const std::set<std::string> kTopKeys = {"vic_version", "backend",  "imu_model", "converged",      "iterations",
                                        "runtime_s",   "cameras",  "imu",       "gravity_target", "residuals"};
const std::set<std::string> kCameraKeys = {"name",          "T_cam_imu",          "timeshift_cam_imu",
                                           "line_delay",    "sigma_rotation_rad", "sigma_translation_m",
                                           "sigma_timeshift_s"};
const std::set<std::string> kImuKeys = {"gyro_scale_misalignment", "gyro_g_sensitivity", "accel_scale_misalignment",
                                        "gyro_bias", "accel_bias"};
const std::set<std::string> kResidualKeys = {"reprojection_rms_px", "normalized_cost"};
// The keys added since (conventions: "keys are stable, more may be added").
const std::set<std::string> kAddedTopKeys = {"observability"};
const std::set<std::string> kAddedResidualKeys = {"visual_normalized_cost", "gyro_rms_rad_s",   "accel_rms_m_s2",
                                                  "imu_normalized_cost",    "pixel_sigma_px",   "outliers_removed",
                                                  "frames_used",            "frames_dropped"};
const std::set<std::string> kGroupKeys = {"name",        "dimension", "estimated",     "observable", "sigma",
                                          "worst_sigma", "threshold", "missing_motion"};

std::set<std::string> united(std::set<std::string> a, const std::set<std::string>& b) {
  a.insert(b.begin(), b.end());
  return a;
}

std::set<std::string> keys(const json& object) {
  std::set<std::string> result;
  for (auto it = object.begin(); it != object.end(); ++it) result.insert(it.key());
  return result;
}

CalibrationResult sample_result() {
  CalibrationResult r;
  r.backend = "ekf-pem";
  r.imu_model = VIC_IMU_SCALE_MISALIGNMENT_GSENS;
  r.converged = true;
  r.iterations = 17;
  r.runtime_s = 0.4123456789;
  for (int c = 0; c < 2; ++c) {
    CameraCalibration cam;
    cam.name = "cam" + std::to_string(c);
    // A rotation about z by 0.3 rad and a translation with non-terminating decimals.
    cam.T_cam_imu.topLeftCorner<3, 3>() << std::cos(0.3), -std::sin(0.3), 0, std::sin(0.3), std::cos(0.3), 0, 0, 0, 1;
    cam.T_cam_imu.topRightCorner<3, 1>() << 1.0 / 3.0, -0.0647 - c, 1e-17;
    cam.timeshift_cam_imu = 0.0031 + c * 1e-9;
    if (c == 1) cam.line_delay = 2.9e-5;
    cam.sigma_rotation_rad << 1e-4, 2e-4, 1.0 / 7.0 * 1e-3;
    cam.sigma_translation_m << 0.001, 0.002, 0.003;
    cam.sigma_timeshift_s = 1e-5;
    r.cameras.push_back(cam);
  }
  for (int i = 0; i < 9; ++i) {
    r.imu.S_g(i / 3, i % 3) = i / 3 >= i % 3 ? 1.0 + 1e-3 * i : 0.0;
    r.imu.T_g(i / 3, i % 3) = 1e-4 * (i - 4);
    r.imu.S_a(i / 3, i % 3) = (i % 4 == 0 ? 1.0 : 0.0) + 1.0 / (1000.0 + i);
  }
  r.gyro_bias << -0.0022, 0.0204, 0.0767;
  r.accel_bias << -0.0030, 0.1200, 0.0671;
  r.gravity_target << 0.1, -0.2, -9.807;
  r.reprojection_rms_px = 0.31;
  r.normalized_cost = 1.02;
  r.visual_normalized_cost = 0.97;
  r.imu_residuals.gyro_rms_rad_s = 1.0 / 3.0 * 1e-3;
  r.imu_residuals.accel_rms_m_s2 = 0.0123;
  r.imu_residuals.normalized_cost = 1.1;
  r.pixel_sigma_px = 0.42;
  r.outliers_removed = 3;
  r.frames_used = 1201;
  r.frames_dropped = 7;
  ParameterGroupReport shift;
  shift.name = "timeshift";
  shift.dimension = 1;
  shift.estimated = true;
  shift.sigma = Eigen::VectorXd::Constant(1, 1e-5);
  shift.worst_sigma = 1e-5;
  shift.threshold = 0.02;
  ParameterGroupReport lever;
  lever.name = "extrinsic_translation";
  lever.dimension = 3;
  lever.estimated = true;
  lever.observable = false;
  lever.sigma = Eigen::Vector3d(0.001, 0.5, 0.002);
  lever.worst_sigma = 0.5;
  lever.threshold = 0.1;
  lever.missing_motion = "rotate about the IMU's y axis";
  ParameterGroupReport fixed;
  fixed.name = "gyro_g_sensitivity";
  fixed.dimension = 9;
  fixed.sigma = Eigen::VectorXd::Zero(9);
  r.observability = {shift, lever, fixed};
  return r;
}

void expect_same_result(const CalibrationResult& a, const CalibrationResult& b) {
  EXPECT_EQ(a.backend, b.backend);
  EXPECT_EQ(a.imu_model, b.imu_model);
  EXPECT_EQ(a.converged, b.converged);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.runtime_s, b.runtime_s);
  ASSERT_EQ(a.cameras.size(), b.cameras.size());
  for (size_t c = 0; c < a.cameras.size(); ++c) {
    EXPECT_EQ(a.cameras[c].name, b.cameras[c].name);
    EXPECT_EQ(a.cameras[c].T_cam_imu, b.cameras[c].T_cam_imu);
    EXPECT_EQ(a.cameras[c].timeshift_cam_imu, b.cameras[c].timeshift_cam_imu);
    EXPECT_EQ(a.cameras[c].line_delay, b.cameras[c].line_delay);
    EXPECT_EQ(a.cameras[c].sigma_rotation_rad, b.cameras[c].sigma_rotation_rad);
    EXPECT_EQ(a.cameras[c].sigma_translation_m, b.cameras[c].sigma_translation_m);
    EXPECT_EQ(a.cameras[c].sigma_timeshift_s, b.cameras[c].sigma_timeshift_s);
  }
  EXPECT_EQ(a.imu.S_g, b.imu.S_g);
  EXPECT_EQ(a.imu.T_g, b.imu.T_g);
  EXPECT_EQ(a.imu.S_a, b.imu.S_a);
  EXPECT_EQ(a.gyro_bias, b.gyro_bias);
  EXPECT_EQ(a.accel_bias, b.accel_bias);
  EXPECT_EQ(a.gravity_target, b.gravity_target);
  EXPECT_EQ(a.reprojection_rms_px, b.reprojection_rms_px);
  EXPECT_EQ(a.normalized_cost, b.normalized_cost);
  EXPECT_EQ(a.visual_normalized_cost, b.visual_normalized_cost);
  EXPECT_EQ(a.imu_residuals.gyro_rms_rad_s, b.imu_residuals.gyro_rms_rad_s);
  EXPECT_EQ(a.imu_residuals.accel_rms_m_s2, b.imu_residuals.accel_rms_m_s2);
  EXPECT_EQ(a.imu_residuals.normalized_cost, b.imu_residuals.normalized_cost);
  EXPECT_EQ(a.pixel_sigma_px, b.pixel_sigma_px);
  EXPECT_EQ(a.outliers_removed, b.outliers_removed);
  EXPECT_EQ(a.frames_used, b.frames_used);
  EXPECT_EQ(a.frames_dropped, b.frames_dropped);
  ASSERT_EQ(a.observability.size(), b.observability.size());
  for (size_t g = 0; g < a.observability.size(); ++g) {
    EXPECT_EQ(a.observability[g].name, b.observability[g].name);
    EXPECT_EQ(a.observability[g].dimension, b.observability[g].dimension);
    EXPECT_EQ(a.observability[g].estimated, b.observability[g].estimated);
    EXPECT_EQ(a.observability[g].observable, b.observability[g].observable);
    EXPECT_EQ(a.observability[g].sigma, b.observability[g].sigma);
    EXPECT_EQ(a.observability[g].worst_sigma, b.observability[g].worst_sigma);
    EXPECT_EQ(a.observability[g].threshold, b.observability[g].threshold);
    EXPECT_EQ(a.observability[g].missing_motion, b.observability[g].missing_motion);
  }
}

TEST(ResultJson, KeysAreTheConventionsAndTheDocumentedAdditions) {
  const json j = result_to_json(sample_result());
  EXPECT_EQ(keys(j), united(kTopKeys, kAddedTopKeys));
  ASSERT_EQ(j["cameras"].size(), 2u);
  for (const json& cam : j["cameras"]) EXPECT_EQ(keys(cam), kCameraKeys);
  EXPECT_EQ(keys(j["imu"]), kImuKeys);
  EXPECT_EQ(keys(j["residuals"]), united(kResidualKeys, kAddedResidualKeys));
  ASSERT_EQ(j["observability"].size(), 3u);
  for (const json& group : j["observability"]) EXPECT_EQ(keys(group), kGroupKeys);
  EXPECT_TRUE(j["residuals"]["frames_used"].is_number_integer());
  EXPECT_EQ(j["observability"][1]["sigma"].size(), 3u);
  EXPECT_EQ(j["observability"][1]["missing_motion"], "rotate about the IMU's y axis");
  EXPECT_TRUE(j["observability"][0]["missing_motion"].is_null());
}

TEST(ResultJson, OlderResultsWithoutTheAddedKeysStillRead) {
  json j = result_to_json(sample_result());
  j.erase("observability");
  for (const std::string& key : kAddedResidualKeys) j["residuals"].erase(key);
  const CalibrationResult r = result_from_json(j, "old.json");
  EXPECT_TRUE(r.observability.empty());
  EXPECT_EQ(r.frames_used, 0);
  EXPECT_EQ(r.reprojection_rms_px, 0.31);
}

TEST(ResultJson, ValuesAndLayout) {
  const CalibrationResult r = sample_result();
  const json j = result_to_json(r);
  EXPECT_EQ(j["vic_version"], std::to_string(VIC_VERSION_MAJOR) + "." + std::to_string(VIC_VERSION_MINOR) + "." +
                                  std::to_string(VIC_VERSION_PATCH));
  EXPECT_EQ(j["backend"], "ekf-pem");
  EXPECT_EQ(j["imu_model"], "scale-misalignment-gsens");
  EXPECT_EQ(j["converged"], true);
  EXPECT_EQ(j["iterations"], 17);
  EXPECT_TRUE(j["iterations"].is_number_integer());
  // Matrices are arrays of rows: [r][c] is row r, column c.
  ASSERT_EQ(j["cameras"][0]["T_cam_imu"].size(), 4u);
  for (int row = 0; row < 4; ++row) {
    ASSERT_EQ(j["cameras"][0]["T_cam_imu"][row].size(), 4u);
    for (int col = 0; col < 4; ++col) {
      EXPECT_EQ(j["cameras"][0]["T_cam_imu"][row][col], r.cameras[0].T_cam_imu(row, col));
    }
  }
  EXPECT_EQ(j["cameras"][0]["T_cam_imu"][0][1], -std::sin(0.3));
  EXPECT_EQ(j["cameras"][0]["T_cam_imu"][0][3], 1.0 / 3.0);
  EXPECT_TRUE(j["cameras"][0]["line_delay"].is_null());
  EXPECT_EQ(j["cameras"][1]["line_delay"], 2.9e-5);
  EXPECT_EQ(j["imu"]["gyro_g_sensitivity"][0][2], r.imu.T_g(0, 2));
  EXPECT_EQ(j["imu"]["gyro_scale_misalignment"][0][1], 0.0);  // S_g lower triangular
  EXPECT_EQ(j["gravity_target"][2], -9.807);
  EXPECT_EQ(j["residuals"]["normalized_cost"], 1.02);
}

TEST(ResultJson, RoundTripsThroughJsonTextExactly) {
  const CalibrationResult r = sample_result();
  const std::string text = result_to_json(r).dump(2);
  const CalibrationResult back = result_from_json(json::parse(text), "result.json");
  expect_same_result(r, back);
  EXPECT_EQ(result_to_json(back).dump(), result_to_json(r).dump());
}

TEST(ResultJson, YamlHoldsTheSameContent) {
  const CalibrationResult r = sample_result();
  const YAML::Node y = YAML::Load(result_to_yaml(r));
  std::set<std::string> top;
  for (const auto& kv : y) top.insert(kv.first.as<std::string>());
  EXPECT_EQ(top, united(kTopKeys, kAddedTopKeys));
  EXPECT_EQ(y["backend"].as<std::string>(), "ekf-pem");
  EXPECT_EQ(y["imu_model"].as<std::string>(), "scale-misalignment-gsens");
  EXPECT_EQ(y["converged"].as<bool>(), true);
  EXPECT_EQ(y["iterations"].as<int>(), 17);
  EXPECT_EQ(y["runtime_s"].as<double>(), r.runtime_s);
  ASSERT_EQ(y["cameras"].size(), 2u);
  for (int row = 0; row < 4; ++row) {
    for (int col = 0; col < 4; ++col) {
      EXPECT_EQ(y["cameras"][1]["T_cam_imu"][row][col].as<double>(), r.cameras[1].T_cam_imu(row, col));
    }
  }
  EXPECT_TRUE(y["cameras"][0]["line_delay"].IsNull());
  EXPECT_EQ(y["cameras"][1]["line_delay"].as<double>(), 2.9e-5);
  for (int i = 0; i < 9; ++i) {
    EXPECT_EQ(y["imu"]["accel_scale_misalignment"][i / 3][i % 3].as<double>(), r.imu.S_a(i / 3, i % 3));
  }
  EXPECT_EQ(y["imu"]["gyro_bias"][2].as<double>(), 0.0767);
  EXPECT_EQ(y["residuals"]["reprojection_rms_px"].as<double>(), 0.31);
}

TEST(ResultJson, BadInputNamesTheFileAndKey) {
  const json good = result_to_json(sample_result());
  const auto fails = [](json j, const std::string& phrase) {
    expect_bad_input([&] { result_from_json(j, "truth.json"); }, "truth.json: ", phrase);
  };
  json j = good;
  j.erase("gravity_target");
  fails(j, "missing key 'gravity_target'");
  j = good;
  j["cameras"][1].erase("sigma_timeshift_s");
  fails(j, "cameras[1]: missing key 'sigma_timeshift_s'");
  j = good;
  j["imu_model"] = "full";
  fails(j, "imu_model: unknown IMU model 'full'");
  j = good;
  j["cameras"][0]["T_cam_imu"][3] = {0, 0, 0};
  fails(j, "cameras[0].T_cam_imu: expected a 4x4 array");
  j = good;
  j["cameras"][0]["T_cam_imu"][0][0] = 2.0;
  fails(j, "cameras[0].T_cam_imu: not a rigid transform");
  j = good;
  j["imu"]["accel_scale_misalignment"][2][2] = "one";
  fails(j, "imu.accel_scale_misalignment");
  j = good;
  j["cameras"][0]["sigma_translation_m"][1] = -0.1;
  fails(j, "cameras[0].sigma_translation_m: must be >= 0");
  j = good;
  j["iterations"] = 2.5;
  fails(j, "iterations: expected a non-negative integer");
  j = good;
  j["converged"] = "yes";
  fails(j, "converged: expected true or false");
  j = good;
  j["residuals"]["normalized_cost"] = nullptr;
  fails(j, "residuals.normalized_cost: expected a number");
  j = good;
  j["cameras"] = json::object();
  fails(j, "cameras: expected an array");
  fails(json::array(), "expected a JSON object");
  // The added keys are checked when present.
  j = good;
  j["residuals"]["frames_used"] = -1;
  fails(j, "residuals.frames_used: expected a non-negative integer");
  j = good;
  j["observability"][1].erase("threshold");
  fails(j, "observability[1]: missing key 'threshold'");
  j = good;
  j["observability"][0]["estimated"] = 1;
  fails(j, "observability[0].estimated: expected true or false");
}

}  // namespace
}  // namespace vic::test
