#include "io/result_json.hpp"

#include <yaml-cpp/yaml.h>

#include <Eigen/LU>
#include <cmath>

#include "common/error.hpp"
#include "io/number_format.hpp"
#include "vic/vic_version.h"

namespace vic {
namespace {

using nlohmann::json;

template <int R, int C>
json matrix_json(const Eigen::Matrix<double, R, C>& m) {
  json rows = json::array();
  for (int r = 0; r < R; ++r) {
    json row = json::array();
    for (int c = 0; c < C; ++c) row.push_back(m(r, c));
    rows.push_back(std::move(row));
  }
  return rows;
}

json vector_json(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

json dynamic_vector_json(const Eigen::VectorXd& v) {
  json values = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) values.push_back(v[i]);
  return values;
}

json observability_json(const std::vector<ParameterGroupReport>& groups) {
  json reports = json::array();
  for (const ParameterGroupReport& g : groups) {
    reports.push_back({{"name", g.name},
                       {"dimension", g.dimension},
                       {"estimated", g.estimated},
                       {"observable", g.observable},
                       {"sigma", dynamic_vector_json(g.sigma)},
                       {"worst_sigma", g.worst_sigma},
                       {"threshold", g.threshold},
                       {"missing_motion", g.missing_motion.empty() ? json(nullptr) : json(g.missing_motion)}});
  }
  return reports;
}

// ekf-pem's validation statistics (Hol 2010 Sec. 5, Fig. 7; estimate/ekf_validation.hpp).
json innovations_json(const InnovationStatistics& s) {
  return {{"frames", s.frames},
          {"count", s.count},
          {"mean", s.mean},
          {"variance", s.variance},
          {"log_likelihood", s.log_likelihood},
          {"ljung_box",
           {{"statistic", s.whiteness_q},
            {"dof", s.whiteness_lags},
            {"p_value", s.whiteness_p},
            {"critical_95", s.whiteness_q_critical}}},
          {"histogram",
           {{"edges", s.histogram_edges}, {"counts", s.histogram_counts}, {"expected_normal", s.histogram_expected}}}};
}

json validation_json(const CalibrationResult& r) {
  json v = innovations_json(r.validation_innovations);
  v["initial_guess"] = r.validation_innovations_initial.count > 0 ? innovations_json(r.validation_innovations_initial)
                                                                  : json(nullptr);
  return v;
}

std::string version_string() {
  return std::to_string(VIC_VERSION_MAJOR) + "." + std::to_string(VIC_VERSION_MINOR) + "." +
         std::to_string(VIC_VERSION_PATCH);
}

// A sequence of numbers on one line ([1, 2, 3]); other sequences and mappings as blocks.
bool is_flat_number_array(const json& j) {
  if (!j.is_array()) return false;
  for (const json& e : j) {
    if (!e.is_number()) return false;
  }
  return true;
}

void emit_yaml(YAML::Emitter& out, const json& j) {
  switch (j.type()) {
    case json::value_t::object:
      out << YAML::BeginMap;
      for (auto it = j.begin(); it != j.end(); ++it) {
        out << YAML::Key << it.key() << YAML::Value;
        emit_yaml(out, it.value());
      }
      out << YAML::EndMap;
      break;
    case json::value_t::array:
      if (is_flat_number_array(j)) out << YAML::Flow;
      out << YAML::BeginSeq;
      for (const json& e : j) emit_yaml(out, e);
      out << YAML::EndSeq;
      break;
    case json::value_t::number_float:
      out << format_yaml_double(j.get<double>());
      break;
    case json::value_t::number_integer:
    case json::value_t::number_unsigned:
      out << j.dump();
      break;
    case json::value_t::boolean:
      out << j.get<bool>();
      break;
    case json::value_t::string:
      out << j.get<std::string>();
      break;
    default:
      out << YAML::Null;
      break;
  }
}

// Reads result JSON with a dotted path for each message.
class Reader {
 public:
  explicit Reader(const std::string& file) : file_(file) {}

  [[noreturn]] void fail(const std::string& where, const std::string& reason) const {
    throw_bad_input(file_, 0, (where.empty() ? "" : where + ": ") + reason);
  }
  const json& key(const json& object, const std::string& where, const char* name) const {
    if (!object.is_object()) fail(where, "expected an object");
    const auto it = object.find(name);
    if (it == object.end()) fail(where, std::string("missing key '") + name + "'");
    return *it;
  }
  static std::string join(const std::string& where, const char* name) {
    return where.empty() ? name : where + "." + name;
  }
  double number(const json& object, const std::string& where, const char* name) const {
    const json& value = key(object, where, name);
    if (!value.is_number()) fail(join(where, name), "expected a number, got " + value.dump());
    const double x = value.get<double>();
    if (!std::isfinite(x)) fail(join(where, name), "not finite");
    return x;
  }
  double non_negative(const json& object, const std::string& where, const char* name) const {
    const double x = number(object, where, name);
    if (x < 0.0) fail(join(where, name), "must be >= 0, got " + format_double(x));
    return x;
  }
  std::string text(const json& object, const std::string& where, const char* name) const {
    const json& value = key(object, where, name);
    if (!value.is_string()) fail(join(where, name), "expected a string, got " + value.dump());
    return value.get<std::string>();
  }
  template <int R, int C>
  Eigen::Matrix<double, R, C> matrix(const json& object, const std::string& where, const char* name) const {
    const json& value = key(object, where, name);
    const std::string path = join(where, name);
    const std::string shape = std::to_string(R) + "x" + std::to_string(C);
    if (!value.is_array() || value.size() != R) fail(path, "expected a " + shape + " array of rows");
    Eigen::Matrix<double, R, C> m;
    for (int r = 0; r < R; ++r) {
      const json& row = value[r];
      if (!row.is_array() || row.size() != C) fail(path, "expected a " + shape + " array of rows");
      for (int c = 0; c < C; ++c) {
        if (!row[c].is_number() || !std::isfinite(row[c].get<double>())) {
          fail(path, "row " + std::to_string(r) + " has a non-number or non-finite entry");
        }
        m(r, c) = row[c].get<double>();
      }
    }
    return m;
  }
  Eigen::Vector3d vector3(const json& object, const std::string& where, const char* name, bool non_negative) const {
    const json& value = key(object, where, name);
    const std::string path = join(where, name);
    if (!value.is_array() || value.size() != 3) fail(path, "expected an array of 3 numbers");
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) {
      if (!value[i].is_number() || !std::isfinite(value[i].get<double>())) fail(path, "expected 3 finite numbers");
      v[i] = value[i].get<double>();
      if (non_negative && v[i] < 0.0) fail(path, "must be >= 0");
    }
    return v;
  }

 private:
  std::string file_;
};

InnovationStatistics read_innovations(const Reader& in, const json& v, const std::string& where) {
  InnovationStatistics s;
  const auto count = [&](const json& object, const std::string& at, const char* name) {
    const json& value = in.key(object, at, name);
    if (!value.is_number_integer() || value.get<int64_t>() < 0 || value.get<int64_t>() > INT32_MAX) {
      in.fail(Reader::join(at, name), "expected a non-negative integer, got " + value.dump());
    }
    return value.get<int>();
  };
  s.frames = count(v, where, "frames");
  s.count = count(v, where, "count");
  s.mean = in.number(v, where, "mean");
  s.variance = in.non_negative(v, where, "variance");
  s.log_likelihood = in.number(v, where, "log_likelihood");
  const std::string lb = Reader::join(where, "ljung_box");
  const json& ljung_box = in.key(v, where, "ljung_box");
  s.whiteness_q = in.non_negative(ljung_box, lb, "statistic");
  s.whiteness_lags = count(ljung_box, lb, "dof");
  s.whiteness_p = in.non_negative(ljung_box, lb, "p_value");
  s.whiteness_q_critical = in.non_negative(ljung_box, lb, "critical_95");
  if (s.whiteness_p > 1.0) in.fail(lb + ".p_value", "must be <= 1");
  const std::string hw = Reader::join(where, "histogram");
  const json& histogram = in.key(v, where, "histogram");
  const auto numbers = [&](const char* name, std::vector<double>* out) {
    const json& a = in.key(histogram, hw, name);
    if (!a.is_array()) in.fail(hw + "." + name, "expected an array of numbers");
    for (const json& e : a) {
      if (!e.is_number() || !std::isfinite(e.get<double>())) in.fail(hw + "." + name, "expected finite numbers");
      out->push_back(e.get<double>());
    }
  };
  numbers("edges", &s.histogram_edges);
  numbers("expected_normal", &s.histogram_expected);
  const json& counts = in.key(histogram, hw, "counts");
  if (!counts.is_array()) in.fail(hw + ".counts", "expected an array of counts");
  for (const json& e : counts) {
    if (!e.is_number_integer() || e.get<int64_t>() < 0 || e.get<int64_t>() > INT32_MAX) {
      in.fail(hw + ".counts", "expected non-negative integers");
    }
    s.histogram_counts.push_back(e.get<int>());
  }
  if (s.histogram_counts.size() != s.histogram_expected.size() ||
      s.histogram_edges.size() != s.histogram_counts.size() + 1) {
    in.fail(hw, "expected one more edge than counts and as many expected_normal as counts");
  }
  return s;
}

std::vector<ParameterGroupReport> read_observability(const Reader& in, const json& groups) {
  if (!groups.is_array()) in.fail("observability", "expected an array");
  std::vector<ParameterGroupReport> reports;
  for (size_t i = 0; i < groups.size(); ++i) {
    const std::string where = "observability[" + std::to_string(i) + "]";
    const json& gj = groups[i];
    ParameterGroupReport g;
    g.name = in.text(gj, where, "name");
    const json& dimension = in.key(gj, where, "dimension");
    if (!dimension.is_number_integer() || dimension.get<int64_t>() < 0 || dimension.get<int64_t>() > 1000) {
      in.fail(where + ".dimension", "expected a non-negative integer, got " + dimension.dump());
    }
    g.dimension = dimension.get<int>();
    const auto flag = [&](const char* name) {
      const json& value = in.key(gj, where, name);
      if (!value.is_boolean()) in.fail(where + "." + name, "expected true or false, got " + value.dump());
      return value.get<bool>();
    };
    g.estimated = flag("estimated");
    g.observable = flag("observable");
    const json& sigma = in.key(gj, where, "sigma");
    if (!sigma.is_array()) in.fail(where + ".sigma", "expected an array of numbers");
    g.sigma.resize(static_cast<Eigen::Index>(sigma.size()));
    for (size_t k = 0; k < sigma.size(); ++k) {
      if (!sigma[k].is_number() || !(sigma[k].get<double>() >= 0.0)) {
        in.fail(where + ".sigma", "expected numbers >= 0");
      }
      g.sigma[static_cast<Eigen::Index>(k)] = sigma[k].get<double>();
    }
    g.worst_sigma = in.non_negative(gj, where, "worst_sigma");
    g.threshold = in.non_negative(gj, where, "threshold");
    const json& motion = in.key(gj, where, "missing_motion");
    if (!motion.is_null()) g.missing_motion = in.text(gj, where, "missing_motion");
    reports.push_back(std::move(g));
  }
  return reports;
}

}  // namespace

json result_to_json(const CalibrationResult& r) {
  const char* model_name = imu_model_name(r.imu_model);
  if (model_name == nullptr) {
    throw Error(VIC_ERROR_INVALID_ARGUMENT, "result_to_json: unknown IMU model " + std::to_string(r.imu_model));
  }
  json cameras = json::array();
  for (const CameraCalibration& c : r.cameras) {
    json camera = {{"name", c.name},
                   {"T_cam_imu", matrix_json(c.T_cam_imu)},
                   {"timeshift_cam_imu", c.timeshift_cam_imu},
                   {"line_delay", c.line_delay ? json(*c.line_delay) : json(nullptr)},
                   {"sigma_rotation_rad", vector_json(c.sigma_rotation_rad)},
                   {"sigma_translation_m", vector_json(c.sigma_translation_m)},
                   {"sigma_timeshift_s", c.sigma_timeshift_s}};
    // Model extensions: present only when estimated.
    if (c.line_delay && c.sigma_line_delay > 0.0) camera["sigma_line_delay"] = c.sigma_line_delay;
    if (c.camera && c.sigma_camera_params.size() == c.camera->num_params()) {  // intrinsics estimated
      const Eigen::VectorXd& params = c.camera->params();
      const int n_intrinsics = c.camera->num_intrinsics();
      const int n_distortion = c.camera->num_params() - n_intrinsics;
      camera["camera_model"] = c.camera->camera_model_name();
      camera["distortion_model"] = c.camera->distortion_model_name();
      camera["intrinsics"] = dynamic_vector_json(params.head(n_intrinsics));
      camera["distortion_coeffs"] = dynamic_vector_json(params.tail(n_distortion));
      camera["sigma_intrinsics"] = dynamic_vector_json(c.sigma_camera_params.head(n_intrinsics));
      camera["sigma_distortion_coeffs"] = dynamic_vector_json(c.sigma_camera_params.tail(n_distortion));
    }
    cameras.push_back(std::move(camera));
  }
  json j = {{"vic_version", version_string()},
          {"backend", r.backend},
          {"imu_model", model_name},
          {"converged", r.converged},
          {"iterations", r.iterations},
          {"runtime_s", r.runtime_s},
          {"cameras", std::move(cameras)},
          {"imu",
           {{"gyro_scale_misalignment", matrix_json(r.imu.S_g)},
            {"gyro_g_sensitivity", matrix_json(r.imu.T_g)},
            {"accel_scale_misalignment", matrix_json(r.imu.S_a)},
            {"gyro_bias", vector_json(r.gyro_bias)},
            {"accel_bias", vector_json(r.accel_bias)}}},
          {"gravity_target", vector_json(r.gravity_target)},
          {"residuals",
           {{"reprojection_rms_px", r.reprojection_rms_px},
            {"normalized_cost", r.normalized_cost},
            {"visual_normalized_cost", r.visual_normalized_cost},
            {"gyro_rms_rad_s", r.imu_residuals.gyro_rms_rad_s},
            {"accel_rms_m_s2", r.imu_residuals.accel_rms_m_s2},
            {"imu_normalized_cost", r.imu_residuals.normalized_cost},
            {"pixel_sigma_px", r.pixel_sigma_px},
            {"outliers_removed", r.outliers_removed},
            {"frames_used", r.frames_used},
            {"frames_dropped", r.frames_dropped}}},
          {"observability", observability_json(r.observability)}};
  // ekf-pem only: the validation part's normalised innovations (an addition to conventions.md).
  if (r.validation_innovations.count > 0) j["validation"] = validation_json(r);
  return j;
}

std::string json_to_yaml(const json& j) {
  YAML::Emitter out;
  emit_yaml(out, j);
  return std::string(out.c_str()) + "\n";
}

std::string result_to_yaml(const CalibrationResult& r) { return json_to_yaml(result_to_json(r)); }

CalibrationResult result_from_json(const json& j, const std::string& file) {
  const Reader in(file);
  if (!j.is_object()) in.fail("", "expected a JSON object");
  CalibrationResult r;
  in.text(j, "", "vic_version");
  r.backend = in.text(j, "", "backend");
  const std::string model = in.text(j, "", "imu_model");
  if (!imu_model_from_name(model, &r.imu_model)) in.fail("imu_model", "unknown IMU model '" + model + "'");
  const json& converged = in.key(j, "", "converged");
  if (!converged.is_boolean()) in.fail("converged", "expected true or false, got " + converged.dump());
  r.converged = converged.get<bool>();
  const json& iterations = in.key(j, "", "iterations");
  if (!iterations.is_number_integer() || iterations.get<int64_t>() < 0 || iterations.get<int64_t>() > INT32_MAX) {
    in.fail("iterations", "expected a non-negative integer, got " + iterations.dump());
  }
  r.iterations = iterations.get<int>();
  r.runtime_s = in.non_negative(j, "", "runtime_s");

  const json& cameras = in.key(j, "", "cameras");
  if (!cameras.is_array()) in.fail("cameras", "expected an array");
  for (size_t i = 0; i < cameras.size(); ++i) {
    const std::string where = "cameras[" + std::to_string(i) + "]";
    const json& cj = cameras[i];
    CameraCalibration c;
    c.name = in.text(cj, where, "name");
    c.T_cam_imu = in.matrix<4, 4>(cj, where, "T_cam_imu");
    const Eigen::Matrix3d R = c.T_cam_imu.topLeftCorner<3, 3>();
    if (c.T_cam_imu.row(3) != Eigen::RowVector4d(0, 0, 0, 1) ||
        (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 || R.determinant() < 0.0) {
      in.fail(where + ".T_cam_imu",
              "not a rigid transform (rotation block not orthonormal or last row not [0, 0, 0, 1])");
    }
    c.timeshift_cam_imu = in.number(cj, where, "timeshift_cam_imu");
    if (!in.key(cj, where, "line_delay").is_null()) c.line_delay = in.number(cj, where, "line_delay");
    c.sigma_rotation_rad = in.vector3(cj, where, "sigma_rotation_rad", true);
    c.sigma_translation_m = in.vector3(cj, where, "sigma_translation_m", true);
    c.sigma_timeshift_s = in.non_negative(cj, where, "sigma_timeshift_s");
    if (cj.contains("sigma_line_delay")) c.sigma_line_delay = in.non_negative(cj, where, "sigma_line_delay");
    r.cameras.push_back(std::move(c));
  }

  const json& imu = in.key(j, "", "imu");
  r.imu.S_g = in.matrix<3, 3>(imu, "imu", "gyro_scale_misalignment");
  r.imu.T_g = in.matrix<3, 3>(imu, "imu", "gyro_g_sensitivity");
  r.imu.S_a = in.matrix<3, 3>(imu, "imu", "accel_scale_misalignment");
  r.gyro_bias = in.vector3(imu, "imu", "gyro_bias", false);
  r.accel_bias = in.vector3(imu, "imu", "accel_bias", false);
  r.gravity_target = in.vector3(j, "", "gravity_target", false);
  const json& residuals = in.key(j, "", "residuals");
  r.reprojection_rms_px = in.non_negative(residuals, "residuals", "reprojection_rms_px");
  r.normalized_cost = in.non_negative(residuals, "residuals", "normalized_cost");
  // Keys added after the conventions' first set: optional, so that older results still read.
  const auto optional_number = [&](const char* name, double* value) {
    if (residuals.contains(name)) *value = in.non_negative(residuals, "residuals", name);
  };
  const auto optional_count = [&](const char* name, int* value) {
    if (!residuals.contains(name)) return;
    const json& count = residuals[name];
    if (!count.is_number_integer() || count.get<int64_t>() < 0 || count.get<int64_t>() > INT32_MAX) {
      in.fail(std::string("residuals.") + name, "expected a non-negative integer, got " + count.dump());
    }
    *value = count.get<int>();
  };
  optional_number("visual_normalized_cost", &r.visual_normalized_cost);
  optional_number("gyro_rms_rad_s", &r.imu_residuals.gyro_rms_rad_s);
  optional_number("accel_rms_m_s2", &r.imu_residuals.accel_rms_m_s2);
  optional_number("imu_normalized_cost", &r.imu_residuals.normalized_cost);
  optional_number("pixel_sigma_px", &r.pixel_sigma_px);
  optional_count("outliers_removed", &r.outliers_removed);
  optional_count("frames_used", &r.frames_used);
  optional_count("frames_dropped", &r.frames_dropped);
  if (j.contains("observability")) r.observability = read_observability(in, j["observability"]);
  if (j.contains("validation")) {
    const json& v = j["validation"];
    r.validation_innovations = read_innovations(in, v, "validation");
    const json& initial = in.key(v, "validation", "initial_guess");
    if (!initial.is_null()) r.validation_innovations_initial = read_innovations(in, initial, "validation.initial_guess");
  }
  return r;
}

}  // namespace vic
