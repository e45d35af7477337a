#include "io/kalibr_yaml.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>

#include "common/error.hpp"
#include "io/number_format.hpp"
#include "io/yaml_file.hpp"

namespace vic {
namespace {

// The index N of a key "camN", or -1 for any other key.
int camera_index(const std::string& key) {
  if (key.size() < 4 || key.compare(0, 3, "cam") != 0) return -1;
  if (!std::all_of(key.begin() + 3, key.end(), [](unsigned char c) { return std::isdigit(c); })) return -1;
  if (key.size() > 4 && key[3] == '0') return -1;  // "cam01" is not a Kalibr name
  if (key.size() > 7) return -1;
  return std::stoi(key.substr(3));
}

CamchainCamera read_camera(const YamlFile& file, const YamlValue& entry) {
  CamchainCamera camera;
  camera.name = entry.name;
  file.entries(entry);  // a mapping without repeated keys
  const YamlValue camera_model = file.require(entry, "camera_model");
  const YamlValue distortion_model = file.require(entry, "distortion_model");
  const std::string camera_model_name = file.as_string(camera_model);
  const std::string distortion_model_name = file.as_string(distortion_model);
  const std::vector<double> intrinsics = file.as_doubles(file.require(entry, "intrinsics"));
  std::vector<double> distortion;
  if (const std::optional<YamlValue> coeffs = file.find(entry, "distortion_coeffs")) {
    distortion = file.as_doubles(*coeffs);
  } else if (distortion_model_name != "none") {
    file.fail(entry, "missing key 'distortion_coeffs'");
  }
  const YamlValue resolution = file.require(entry, "resolution");
  const std::vector<YamlValue> size = file.elements(resolution);
  if (size.size() != 2) {
    file.fail(resolution, "expected [width, height], got " + std::to_string(size.size()) + " values");
  }
  const int width = file.as_positive_int(size[0]);
  const int height = file.as_positive_int(size[1]);
  try {
    camera.model = make_camera(camera_model_name, distortion_model_name, intrinsics, distortion, width, height);
  } catch (const Error& e) {
    if (e.status() != VIC_ERROR_BAD_INPUT) throw;
    file.fail(camera_model, e.what());
  }
  if (const std::optional<YamlValue> T = file.find(entry, "T_cam_imu")) camera.T_cam_imu = file.as_transform(*T);
  if (const std::optional<YamlValue> T = file.find(entry, "T_cn_cnm1")) camera.T_cn_cnm1 = file.as_transform(*T);
  if (const std::optional<YamlValue> shift = file.find(entry, "timeshift_cam_imu")) {
    camera.timeshift_cam_imu = file.as_double(*shift);
  }
  if (const std::optional<YamlValue> overlaps = file.find(entry, "cam_overlaps")) {
    std::vector<int> indices;
    for (const YamlValue& index : file.elements(*overlaps)) indices.push_back(file.as_int(index));
    camera.cam_overlaps = std::move(indices);
  }
  if (const std::optional<YamlValue> topic = file.find(entry, "rostopic")) camera.rostopic = file.as_string(*topic);
  return camera;
}

void emit_numbers(YAML::Emitter& out, const double* values, int n) {
  out << YAML::Flow << YAML::BeginSeq;
  for (int i = 0; i < n; ++i) out << format_yaml_double(values[i]);
  out << YAML::EndSeq;
}

void emit_transform(YAML::Emitter& out, const char* key, const Eigen::Matrix4d& T) {
  out << YAML::Key << key << YAML::Value << YAML::BeginSeq;
  for (int r = 0; r < 4; ++r) {
    const Eigen::RowVector4d row = T.row(r);
    emit_numbers(out, row.data(), 4);
  }
  out << YAML::EndSeq;
}

std::string finish(const YAML::Emitter& out) { return std::string(out.c_str()) + "\n"; }

}  // namespace

std::vector<CamchainCamera> read_camchain_yaml(const std::string& path) {
  const YamlFile file(path);
  const std::vector<YamlValue> entries = file.entries(file.root());
  std::vector<const YamlValue*> by_index;
  for (const YamlValue& entry : entries) {
    const int index = camera_index(entry.name);
    if (index < 0) continue;
    if (by_index.size() <= static_cast<size_t>(index)) by_index.resize(index + 1, nullptr);
    by_index[index] = &entry;
  }
  if (by_index.empty()) file.fail(file.root(), "no camera: expected keys cam0, cam1, ...");
  std::vector<CamchainCamera> cameras;
  for (size_t i = 0; i < by_index.size(); ++i) {
    if (by_index[i] == nullptr) {
      const YamlValue* next = *std::find_if(by_index.begin() + i, by_index.end(), [](auto* e) { return e; });
      file.fail(*next, "cam" + std::to_string(i) + " is missing: cameras are numbered from cam0 without gaps");
    }
    cameras.push_back(read_camera(file, *by_index[i]));
  }
  return cameras;
}

ImuNoise read_imu_yaml(const std::string& path) {
  const YamlFile file(path);
  file.entries(file.root());
  const std::optional<YamlValue> imu0 = file.find(file.root(), "imu0");
  const YamlValue root = imu0 && !file.find(file.root(), "gyroscope_noise_density") ? *imu0 : file.root();
  file.entries(root);
  ImuNoise noise;
  noise.gyroscope_noise_density = file.as_positive(file.require(root, "gyroscope_noise_density"));
  noise.gyroscope_random_walk = file.as_positive(file.require(root, "gyroscope_random_walk"));
  noise.accelerometer_noise_density = file.as_positive(file.require(root, "accelerometer_noise_density"));
  noise.accelerometer_random_walk = file.as_positive(file.require(root, "accelerometer_random_walk"));
  noise.update_rate = file.as_positive(file.require(root, "update_rate"));
  return noise;
}

Target read_target_yaml(const std::string& path) {
  const YamlFile file(path);
  const YamlValue& root = file.root();
  file.entries(root);
  const YamlValue type = file.require(root, "target_type");
  const std::string type_name = file.as_string(type);
  Target target;
  if (type_name == "aprilgrid") {
    const int rows = file.as_positive_int(file.require(root, "tagRows"));
    const int cols = file.as_positive_int(file.require(root, "tagCols"));
    const double size = file.as_positive(file.require(root, "tagSize"));
    const double spacing = file.as_positive(file.require(root, "tagSpacing"));
    int border_bits = 2;
    if (const std::optional<YamlValue> bits = file.find(root, "tagBorderBits")) {
      border_bits = file.as_positive_int(*bits);
    }
    target = Target::aprilgrid(rows, cols, size, spacing, border_bits);
  } else if (type_name == "checkerboard") {
    const int rows = file.as_positive_int(file.require(root, "targetRows"));
    const int cols = file.as_positive_int(file.require(root, "targetCols"));
    const double row_spacing = file.as_positive(file.require(root, "rowSpacingMeters"));
    const double col_spacing = file.as_positive(file.require(root, "colSpacingMeters"));
    target = Target::checkerboard(rows, cols, row_spacing, col_spacing);
  } else {
    file.fail(type, "unknown target_type '" + type_name + "'; expected aprilgrid or checkerboard");
  }
  try {
    target.validate();
  } catch (const Error& e) {
    if (e.status() != VIC_ERROR_BAD_INPUT) throw;
    file.fail(type, e.what());
  }
  return target;
}

std::string camchain_yaml(const std::vector<CamchainCamera>& cameras) {
  // Keys in the order Kalibr writes them (sorted, as Python's yaml.dump does).
  YAML::Emitter out;
  out << YAML::BeginMap;
  for (const CamchainCamera& camera : cameras) {
    const CameraModel& model = *camera.model;
    const Eigen::VectorXd& params = model.params();
    const int n_intrinsics = model.num_intrinsics();
    out << YAML::Key << camera.name << YAML::Value << YAML::BeginMap;
    if (camera.T_cam_imu) emit_transform(out, "T_cam_imu", *camera.T_cam_imu);
    if (camera.T_cn_cnm1) emit_transform(out, "T_cn_cnm1", *camera.T_cn_cnm1);
    if (camera.cam_overlaps) {
      out << YAML::Key << "cam_overlaps" << YAML::Value << YAML::Flow << YAML::BeginSeq;
      for (const int index : *camera.cam_overlaps) out << index;
      out << YAML::EndSeq;
    }
    out << YAML::Key << "camera_model" << YAML::Value << model.camera_model_name();
    out << YAML::Key << "distortion_coeffs" << YAML::Value;
    emit_numbers(out, params.data() + n_intrinsics, model.num_params() - n_intrinsics);
    out << YAML::Key << "distortion_model" << YAML::Value << model.distortion_model_name();
    out << YAML::Key << "intrinsics" << YAML::Value;
    emit_numbers(out, params.data(), n_intrinsics);
    out << YAML::Key << "resolution" << YAML::Value << YAML::Flow << YAML::BeginSeq << model.width()
        << model.height() << YAML::EndSeq;
    if (!camera.rostopic.empty()) out << YAML::Key << "rostopic" << YAML::Value << camera.rostopic;
    if (camera.timeshift_cam_imu) {
      out << YAML::Key << "timeshift_cam_imu" << YAML::Value << format_yaml_double(*camera.timeshift_cam_imu);
    }
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  return finish(out);
}

std::string imu_yaml(const ImuNoise& noise) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  const auto key = [&out](const char* name, double value) {
    out << YAML::Key << name << YAML::Value << format_yaml_double(value);
  };
  key("accelerometer_noise_density", noise.accelerometer_noise_density);
  key("accelerometer_random_walk", noise.accelerometer_random_walk);
  key("gyroscope_noise_density", noise.gyroscope_noise_density);
  key("gyroscope_random_walk", noise.gyroscope_random_walk);
  key("update_rate", noise.update_rate);
  out << YAML::EndMap;
  return finish(out);
}

std::string target_yaml(const Target& target) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  if (target.type == VIC_TARGET_APRILGRID) {
    out << YAML::Key << "target_type" << YAML::Value << YAML::SingleQuoted << "aprilgrid";
    out << YAML::Key << "tagCols" << YAML::Value << target.cols;
    out << YAML::Key << "tagRows" << YAML::Value << target.rows;
    out << YAML::Key << "tagSize" << YAML::Value << format_yaml_double(target.tag_size);
    out << YAML::Key << "tagSpacing" << YAML::Value << format_yaml_double(target.tag_spacing);
    out << YAML::Key << "tagBorderBits" << YAML::Value << target.border_bits;
  } else {
    out << YAML::Key << "target_type" << YAML::Value << YAML::SingleQuoted << "checkerboard";
    out << YAML::Key << "targetCols" << YAML::Value << target.cols;
    out << YAML::Key << "targetRows" << YAML::Value << target.rows;
    out << YAML::Key << "rowSpacingMeters" << YAML::Value << format_yaml_double(target.row_spacing);
    out << YAML::Key << "colSpacingMeters" << YAML::Value << format_yaml_double(target.col_spacing);
  }
  out << YAML::EndMap;
  return finish(out);
}

}  // namespace vic
