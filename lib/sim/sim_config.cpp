#include "sim/sim_config.hpp"

#include <yaml-cpp/yaml.h>

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <memory>
#include <optional>
#include <utility>

#include "common/error.hpp"
#include "io/number_format.hpp"
#include "io/yaml_file.hpp"
#include "models/camera.hpp"
#include "sim/camchain_error.hpp"

namespace vic {
namespace {

// Hand-held calibration motion must be sampled by the IMU at >= this many samples per period.
constexpr double kMinImuSamplesPerMotionPeriod = 10.0;
constexpr double kMaxRotationAmplitudeRad = 1.2;  // keeps the tilt angle away from the Euler pole
constexpr double kMinTargetClearanceM = 0.05;
constexpr double kMaxImuSamples = 1e8;

Eigen::Matrix3d nearest_rotation(const Eigen::Matrix3d& M) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  return svd.matrixU() * svd.matrixV().transpose();
}

struct Problem {
  std::string key;  // dotted config key the problem is about
  std::string reason;
};

// Collects the first problem of a configuration; every check after it is skipped.
class Checker {
 public:
  void require(bool ok, const char* key, const std::string& reason) {
    if (!problem_ && !ok) problem_ = Problem{key, reason};
  }
  void positive(double v, const char* key) {
    require(std::isfinite(v) && v > 0.0, key, "must be positive, got " + format_double(v));
  }
  void non_negative(double v, const char* key) {
    require(std::isfinite(v) && v >= 0.0, key, "must be >= 0, got " + format_double(v));
  }
  void finite(bool all_finite, const char* key) { require(all_finite, key, "must be finite"); }
  // Runs `make` (which throws vic::Error(VIC_ERROR_BAD_INPUT, reason) on invalid input) unless a
  // problem was found already.
  template <typename F>
  void constructible(const F& make, const char* key) {
    if (problem_) return;
    try {
      make();
    } catch (const Error& e) {
      if (e.status() != VIC_ERROR_BAD_INPUT) throw;
      problem_ = Problem{key, e.what()};
    }
  }
  bool ok() const { return !problem_; }
  const std::optional<Problem>& problem() const { return problem_; }

 private:
  std::optional<Problem> problem_;
};

std::optional<Problem> find_problem(const SimConfig& c) {
  Checker check;
  check.positive(c.duration_s, "duration_s");
  check.positive(c.imu_rate_hz, "imu_rate_hz");
  check.positive(c.camera_rate_hz, "camera_rate_hz");
  check.require(c.duration_s * c.imu_rate_hz <= kMaxImuSamples, "duration_s",
                "duration_s x imu_rate_hz exceeds " + format_double(kMaxImuSamples) + " IMU samples");
  check.finite(std::isfinite(c.timeshift_cam_imu), "timeshift_cam_imu");
  check.finite(std::isfinite(c.line_delay), "line_delay");
  check.require(std::abs(c.line_delay) * c.camera.height < 1.0 / c.camera_rate_hz, "line_delay",
                "the readout |line_delay| x height must be shorter than the frame period");
  check.require(c.duration_s >= 2.0 * (kSimEdgeMarginS + 0.5 * c.camera.height * std::abs(c.line_delay)),
                "duration_s",
                "too short for a camera frame (the IMU runs " + format_double(kSimEdgeMarginS) +
                    " s before the first exposure and after the last)");
  check.require(std::isfinite(c.static_start_s) && c.static_start_s >= 0.0 && c.static_start_s < c.duration_s,
                "static_start_s", "must be in [0, duration_s), got " + format_double(c.static_start_s));

  const TrajectoryConfig& tr = c.trajectory;
  check.positive(tr.standoff_m, "trajectory.standoff_m");
  check.non_negative(tr.ramp_s, "trajectory.ramp_s");
  check.require(!(c.static_start_s > 0.0 && tr.ramp_s == 0.0 && tr.type == TrajectoryType::kSinusoid),
                "trajectory.ramp_s", "must be positive after a static start (the motion would jump)");
  check.finite(tr.rotation_amplitude_rad.allFinite(), "trajectory.rotation_amplitude_rad");
  check.finite(tr.rotation_phase_rad.allFinite(), "trajectory.rotation_phase_rad");
  check.finite(tr.position_amplitude_m.allFinite(), "trajectory.position_amplitude_m");
  check.finite(tr.position_phase_rad.allFinite(), "trajectory.position_phase_rad");
  check.require(tr.rotation_amplitude_rad.cwiseAbs().maxCoeff() <= kMaxRotationAmplitudeRad,
                "trajectory.rotation_amplitude_rad",
                "each amplitude must be at most " + format_double(kMaxRotationAmplitudeRad) + " rad");
  const double max_frequency = c.imu_rate_hz / kMinImuSamplesPerMotionPeriod;
  const std::string frequency_range = "each frequency must be in [0, imu_rate_hz / " +
                                      format_double(kMinImuSamplesPerMotionPeriod) + "] = [0, " +
                                      format_double(max_frequency) + "] Hz";
  for (const auto& [key, f] : {std::make_pair("trajectory.rotation_frequency_hz", &tr.rotation_frequency_hz),
                               std::make_pair("trajectory.position_frequency_hz", &tr.position_frequency_hz)}) {
    check.require(f->allFinite() && f->minCoeff() >= 0.0 && f->maxCoeff() <= max_frequency, key, frequency_range);
  }
  check.require(tr.standoff_m - std::abs(tr.position_amplitude_m.z()) >= kMinTargetClearanceM,
                "trajectory.standoff_m",
                "the camera would reach the target: standoff_m must exceed |position_amplitude_m[2]| by " +
                    format_double(kMinTargetClearanceM) + " m");

  std::unique_ptr<CameraModel> true_camera;
  check.constructible([&] {
    true_camera = make_camera(c.camera.camera_model, c.camera.distortion_model, c.camera.intrinsics,
                              c.camera.distortion_coeffs, c.camera.width, c.camera.height);
  }, "camera");
  const CamchainError& ce = c.camchain_error;
  check.positive(ce.focal_scale, "camchain_error.focal_scale");
  check.finite(ce.principal_point_offset_px.allFinite(), "camchain_error.principal_point_offset_px");
  const auto is_finite = [](double d) { return std::isfinite(d); };
  check.finite(std::all_of(ce.distortion_delta.begin(), ce.distortion_delta.end(), is_finite),
               "camchain_error.distortion_delta");
  check.constructible([&] { apply_camchain_error(*true_camera, ce); }, "camchain_error");

  check.constructible([&] { c.target.validate(); }, "target");
  check.require(std::isfinite(c.target_tilt_rad) && std::abs(c.target_tilt_rad) <= M_PI / 2, "target_tilt_rad",
                "must be in [-pi/2, pi/2], got " + format_double(c.target_tilt_rad));
  check.finite(std::isfinite(c.target_roll_rad), "target_roll_rad");

  check.require(c.T_cam_imu.allFinite() && c.T_cam_imu.row(3) == Eigen::RowVector4d(0, 0, 0, 1), "T_cam_imu",
                "must be finite with the last row [0, 0, 0, 1]");
  if (check.ok()) {
    const Eigen::Matrix3d R = c.T_cam_imu.topLeftCorner<3, 3>();
    check.require((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() <= 1e-6 &&
                      R.determinant() > 0.0,
                  "T_cam_imu", "the rotation block is not a rotation matrix");
  }

  check.positive(c.imu_noise.gyroscope_noise_density, "imu_noise.gyroscope_noise_density");
  check.positive(c.imu_noise.gyroscope_random_walk, "imu_noise.gyroscope_random_walk");
  check.positive(c.imu_noise.accelerometer_noise_density, "imu_noise.accelerometer_noise_density");
  check.positive(c.imu_noise.accelerometer_random_walk, "imu_noise.accelerometer_random_walk");
  check.non_negative(c.imu_noise_scale, "imu_noise_scale");
  check.non_negative(c.bias_instability.gyro_sigma, "bias_instability.gyro_sigma");
  check.positive(c.bias_instability.gyro_correlation_time_s, "bias_instability.gyro_correlation_time_s");
  check.non_negative(c.bias_instability.accel_sigma, "bias_instability.accel_sigma");
  check.positive(c.bias_instability.accel_correlation_time_s, "bias_instability.accel_correlation_time_s");
  check.finite(c.gyro_bias.allFinite(), "gyro_bias");
  check.finite(c.accel_bias.allFinite(), "accel_bias");
  check.finite(c.S_g.allFinite(), "S_g");
  check.finite(c.T_g.allFinite(), "T_g");
  check.finite(c.S_a.allFinite(), "S_a");
  check.require(c.S_g(0, 1) == 0.0 && c.S_g(0, 2) == 0.0 && c.S_g(1, 2) == 0.0, "S_g",
                "must be lower triangular (S_g = K_g M_g, Nikolic 2016 eq. 10)");
  check.require(c.S_g.diagonal().minCoeff() > 0.0, "S_g", "the scale factors (diagonal) must be positive");
  check.require(c.S_a.diagonal().minCoeff() > 0.0 && c.S_a.determinant() > 0.0, "S_a",
                "must have a positive diagonal and determinant");
  check.non_negative(c.pixel_noise_px, "pixel_noise_px");
  check.non_negative(c.image_blur_px, "image_blur_px");
  check.non_negative(c.image_noise, "image_noise");
  check.require(std::isfinite(c.image_vignetting) && c.image_vignetting >= 0.0 && c.image_vignetting < 1.0,
                "image_vignetting", "must be in [0, 1), got " + format_double(c.image_vignetting));
  check.require(std::isfinite(c.outlier_fraction) && c.outlier_fraction >= 0.0 && c.outlier_fraction <= 1.0,
                "outlier_fraction", "must be in [0, 1], got " + format_double(c.outlier_fraction));
  check.positive(c.outlier_magnitude_px, "outlier_magnitude_px");
  check.positive(c.gravity, "gravity");
  return check.problem();
}

// ---- parsing ---------------------------------------------------------------------------------

class ConfigParser {
 public:
  ConfigParser(const std::string& name, const std::string& text) : file_(name, text) {}

  SimConfig parse() {
    SimConfig c;
    for (const YamlValue& e : entries(file_.root())) {
      const std::string& k = e.name;
      if (k == "seed") c.seed = as_seed(e);
      else if (k == "duration_s") c.duration_s = file_.as_double(e);
      else if (k == "imu_rate_hz") c.imu_rate_hz = file_.as_double(e);
      else if (k == "camera_rate_hz") c.camera_rate_hz = file_.as_double(e);
      else if (k == "timeshift_cam_imu") c.timeshift_cam_imu = file_.as_double(e);
      else if (k == "line_delay") c.line_delay = file_.as_double(e);
      else if (k == "static_start_s") c.static_start_s = file_.as_double(e);
      else if (k == "trajectory") parse_trajectory(e, &c.trajectory);
      else if (k == "camera") parse_camera(e, &c.camera);
      else if (k == "camchain_error") parse_camchain_error(e, &c.camchain_error);
      else if (k == "target") c.target = parse_target(e);
      else if (k == "target_tilt_rad") c.target_tilt_rad = file_.as_double(e);
      else if (k == "target_roll_rad") c.target_roll_rad = file_.as_double(e);
      else if (k == "T_cam_imu") c.T_cam_imu = as_T_cam_imu(e);
      else if (k == "imu_noise") parse_imu_noise(e, &c.imu_noise);
      else if (k == "imu_noise_scale") c.imu_noise_scale = file_.as_double(e);
      else if (k == "bias_instability") parse_bias_instability(e, &c.bias_instability);
      else if (k == "gyro_bias") c.gyro_bias = as_vector3(e);
      else if (k == "accel_bias") c.accel_bias = as_vector3(e);
      else if (k == "S_g") c.S_g = as_matrix3(e);
      else if (k == "T_g") c.T_g = as_matrix3(e);
      else if (k == "S_a") c.S_a = as_matrix3(e);
      else if (k == "pixel_noise_px") c.pixel_noise_px = file_.as_double(e);
      else if (k == "outlier_fraction") c.outlier_fraction = file_.as_double(e);
      else if (k == "outlier_magnitude_px") c.outlier_magnitude_px = file_.as_double(e);
      else if (k == "gravity") c.gravity = file_.as_double(e);
      else if (k == "noise_free") c.noise_free = as_bool(e);
      else if (k == "images") c.images = as_bool(e);
      else if (k == "image_blur_px") c.image_blur_px = file_.as_double(e);
      else if (k == "image_noise") c.image_noise = file_.as_double(e);
      else if (k == "image_vignetting") c.image_vignetting = file_.as_double(e);
      else unknown(e);
    }
    if (update_rate_ && *update_rate_ != c.imu_rate_hz) {
      file_.fail(*update_rate_value_, "must equal imu_rate_hz (" + format_double(c.imu_rate_hz) + ")");
    }
    if (const std::optional<Problem> p = find_problem(c)) fail_at_key(p->key, p->reason);
    return c;
  }

 private:
  std::vector<YamlValue> entries(const YamlValue& map) {
    std::vector<YamlValue> result = file_.entries(map);
    for (const YamlValue& e : result) lines_[e.name] = e.line;
    return result;
  }

  // The message of a cross-key problem goes to the line of its key, or of its nearest given parent.
  [[noreturn]] void fail_at_key(const std::string& key, const std::string& reason) const {
    YamlValue at;
    at.name = key;
    at.line = 0;
    for (std::string k = key;;) {
      const auto it = lines_.find(k);
      if (it != lines_.end()) {
        at.line = it->second;
        break;
      }
      const size_t dot = k.rfind('.');
      if (dot == std::string::npos) break;
      k.resize(dot);
    }
    file_.fail(at, reason);
  }

  [[noreturn]] void unknown(const YamlValue& e) const { file_.fail(e, "unknown key"); }

  uint64_t as_seed(const YamlValue& e) const {
    const std::string text = file_.as_string(e);
    uint64_t seed = 0;
    const std::from_chars_result r = std::from_chars(text.data(), text.data() + text.size(), seed);
    if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size()) {
      file_.fail(e, "expected an integer in [0, 2^64), got '" + text + "'");
    }
    return seed;
  }

  bool as_bool(const YamlValue& e) const {
    bool value = false;
    if (!e.node.IsScalar() || !YAML::convert<bool>::decode(e.node, value)) {
      file_.fail(e, "expected true or false");
    }
    return value;
  }

  Eigen::Vector3d as_vector3(const YamlValue& e) const {
    const std::vector<double> v = file_.as_doubles(e);
    if (v.size() != 3) file_.fail(e, "expected 3 numbers, got " + std::to_string(v.size()));
    return Eigen::Vector3d(v[0], v[1], v[2]);
  }

  Eigen::Vector2d as_vector2(const YamlValue& e) const {
    const std::vector<double> v = file_.as_doubles(e);
    if (v.size() != 2) file_.fail(e, "expected 2 numbers, got " + std::to_string(v.size()));
    return Eigen::Vector2d(v[0], v[1]);
  }

  Eigen::Matrix3d as_matrix3(const YamlValue& e) const {
    const std::vector<YamlValue> rows = file_.elements(e);
    if (rows.size() != 3) file_.fail(e, "expected 3 rows of 3 numbers, got " + std::to_string(rows.size()) + " rows");
    Eigen::Matrix3d M;
    for (int r = 0; r < 3; ++r) M.row(r) = as_vector3(rows[r]).transpose();
    return M;
  }

  Eigen::Matrix4d as_T_cam_imu(const YamlValue& e) const {
    Eigen::Matrix4d T = file_.as_transform(e);
    T.topLeftCorner<3, 3>() = nearest_rotation(T.topLeftCorner<3, 3>());
    return T;
  }

  void parse_trajectory(const YamlValue& map, TrajectoryConfig* t) {
    for (const YamlValue& e : entries(map)) {
      const std::string k = e.name.substr(map.name.size() + 1);
      if (k == "type") {
        const std::string type = file_.as_string(e);
        if (type == "sinusoid") t->type = TrajectoryType::kSinusoid;
        else if (type == "static") t->type = TrajectoryType::kStatic;
        else file_.fail(e, "expected sinusoid or static, got '" + type + "'");
      } else if (k == "standoff_m") t->standoff_m = file_.as_double(e);
      else if (k == "ramp_s") t->ramp_s = file_.as_double(e);
      else if (k == "rotation_amplitude_rad") t->rotation_amplitude_rad = as_vector3(e);
      else if (k == "rotation_frequency_hz") t->rotation_frequency_hz = as_vector3(e);
      else if (k == "rotation_phase_rad") t->rotation_phase_rad = as_vector3(e);
      else if (k == "position_amplitude_m") t->position_amplitude_m = as_vector3(e);
      else if (k == "position_frequency_hz") t->position_frequency_hz = as_vector3(e);
      else if (k == "position_phase_rad") t->position_phase_rad = as_vector3(e);
      else unknown(e);
    }
  }

  void parse_camera(const YamlValue& map, SimCamera* camera) {
    for (const YamlValue& e : entries(map)) {
      const std::string k = e.name.substr(map.name.size() + 1);
      if (k == "camera_model") camera->camera_model = file_.as_string(e);
      else if (k == "distortion_model") camera->distortion_model = file_.as_string(e);
      else if (k == "intrinsics") camera->intrinsics = file_.as_doubles(e);
      else if (k == "distortion_coeffs") camera->distortion_coeffs = file_.as_doubles(e);
      else if (k == "resolution") {
        const std::vector<YamlValue> size = file_.elements(e);
        if (size.size() != 2) file_.fail(e, "expected [width, height], got " + std::to_string(size.size()) + " values");
        camera->width = file_.as_positive_int(size[0]);
        camera->height = file_.as_positive_int(size[1]);
      } else unknown(e);
    }
  }

  void parse_camchain_error(const YamlValue& map, CamchainError* error) {
    for (const YamlValue& e : entries(map)) {
      const std::string k = e.name.substr(map.name.size() + 1);
      if (k == "focal_scale") error->focal_scale = file_.as_double(e);
      else if (k == "principal_point_offset_px") error->principal_point_offset_px = as_vector2(e);
      else if (k == "distortion_delta") error->distortion_delta = file_.as_doubles(e);
      else unknown(e);
    }
  }

  // target.yaml's keys. An AprilGrid's missing keys take the default grid's values; a
  // checkerboard needs all four of its keys.
  Target parse_target(const YamlValue& map) {
    const Target defaults;
    std::string type = "aprilgrid";
    std::map<std::string, YamlValue> given;
    for (const YamlValue& e : entries(map)) {
      const std::string k = e.name.substr(map.name.size() + 1);
      if (k == "target_type") {
        type = file_.as_string(e);
        if (type != "aprilgrid" && type != "checkerboard") {
          file_.fail(e, "expected aprilgrid or checkerboard, got '" + type + "'");
        }
      } else if (k == "tagRows" || k == "tagCols" || k == "tagSize" || k == "tagSpacing" ||
                 k == "tagBorderBits" || k == "targetRows" || k == "targetCols" || k == "rowSpacingMeters" ||
                 k == "colSpacingMeters") {
        given.emplace(k, e);
      } else {
        unknown(e);
      }
    }
    const bool aprilgrid = type == "aprilgrid";
    for (const auto& [k, e] : given) {
      const bool tag_key = k.compare(0, 3, "tag") == 0;
      if (tag_key != aprilgrid) file_.fail(e, "does not apply to a target of type " + type);
    }
    auto integer = [&](const char* k, int fallback) {
      const auto it = given.find(k);
      return it == given.end() ? fallback : file_.as_positive_int(it->second);
    };
    auto number = [&](const char* k, double fallback) {
      const auto it = given.find(k);
      return it == given.end() ? fallback : file_.as_positive(it->second);
    };
    if (!aprilgrid) {
      for (const char* k : {"targetRows", "targetCols", "rowSpacingMeters", "colSpacingMeters"}) {
        if (!given.count(k)) file_.fail(map, std::string("a checkerboard needs '") + k + "'");
      }
    }
    try {
      if (aprilgrid) {
        return Target::aprilgrid(integer("tagRows", defaults.rows), integer("tagCols", defaults.cols),
                                 number("tagSize", defaults.tag_size), number("tagSpacing", defaults.tag_spacing),
                                 integer("tagBorderBits", defaults.border_bits));
      }
      return Target::checkerboard(integer("targetRows", 0), integer("targetCols", 0),
                                  number("rowSpacingMeters", 0), number("colSpacingMeters", 0));
    } catch (const Error& e) {
      if (e.status() != VIC_ERROR_BAD_INPUT) throw;
      file_.fail(map, e.what());
    }
  }

  void parse_imu_noise(const YamlValue& map, ImuNoise* noise) {
    for (const YamlValue& e : entries(map)) {
      const std::string k = e.name.substr(map.name.size() + 1);
      if (k == "gyroscope_noise_density") noise->gyroscope_noise_density = file_.as_double(e);
      else if (k == "gyroscope_random_walk") noise->gyroscope_random_walk = file_.as_double(e);
      else if (k == "accelerometer_noise_density") noise->accelerometer_noise_density = file_.as_double(e);
      else if (k == "accelerometer_random_walk") noise->accelerometer_random_walk = file_.as_double(e);
      else if (k == "update_rate") {
        update_rate_ = file_.as_double(e);
        update_rate_value_ = e;
      } else unknown(e);
    }
  }

  void parse_bias_instability(const YamlValue& map, BiasInstability* b) {
    for (const YamlValue& e : entries(map)) {
      const std::string k = e.name.substr(map.name.size() + 1);
      if (k == "gyro_sigma") b->gyro_sigma = file_.as_double(e);
      else if (k == "gyro_correlation_time_s") b->gyro_correlation_time_s = file_.as_double(e);
      else if (k == "accel_sigma") b->accel_sigma = file_.as_double(e);
      else if (k == "accel_correlation_time_s") b->accel_correlation_time_s = file_.as_double(e);
      else unknown(e);
    }
  }

  YamlFile file_;
  std::map<std::string, long> lines_;
  std::optional<double> update_rate_;
  std::optional<YamlValue> update_rate_value_;
};

bool is_empty_document(const std::string& text) {
  try {
    return YAML::Load(text).IsNull();
  } catch (const YAML::Exception&) {
    return false;  // YamlFile reports the syntax error with its line
  }
}

}  // namespace

Eigen::Matrix4d SimConfig::default_T_cam_imu() {
  // EuRoC MAV cam0 sensor.yaml (Kalibr): T_imu_cam, camera -> IMU.
  Eigen::Matrix4d T_imu_cam;
  T_imu_cam << 0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975,  //
      0.999557249008, 0.0149672133247, 0.025715529948, -0.064676986768,                //
      -0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949,            //
      0.0, 0.0, 0.0, 1.0;
  const Eigen::Matrix3d R_imu_cam = nearest_rotation(T_imu_cam.topLeftCorner<3, 3>());
  Eigen::Matrix4d T_cam_imu = Eigen::Matrix4d::Identity();
  T_cam_imu.topLeftCorner<3, 3>() = R_imu_cam.transpose();
  T_cam_imu.topRightCorner<3, 1>() = -R_imu_cam.transpose() * T_imu_cam.topRightCorner<3, 1>();
  return T_cam_imu;
}

SimConfig parse_sim_config(const std::string& yaml_text, const std::string& name) {
  if (is_empty_document(yaml_text)) {
    SimConfig defaults;
    validate_sim_config(defaults);
    return defaults;
  }
  return ConfigParser(name, yaml_text).parse();
}

void validate_sim_config(const SimConfig& config) {
  if (const std::optional<Problem> p = find_problem(config)) throw_bad_input("", 0, p->key + ": " + p->reason);
}

}  // namespace vic
