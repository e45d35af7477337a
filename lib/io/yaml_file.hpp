// A YAML input file (yaml-cpp) whose accessors check types, ranges and shapes and fail with
// vic::Error(VIC_ERROR_BAD_INPUT, "FILE:LINE: NAME: reason"): the Kalibr files (camchain.yaml,
// imu.yaml, target.yaml) and the simulator's configuration are read through it.
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace vic {

// A node with what messages need: its dotted name ("cam0.intrinsics", "cam0.T_cam_imu[2]") and
// the 1-based line of its key (of the node itself for the root and for sequence elements).
struct YamlValue {
  std::string name;
  YAML::Node node;
  long line = 1;
};

class YamlFile {
 public:
  // Reads and parses `path`; the document must be a mapping. Throws on an unreadable file, a
  // syntax error (with its line) or another document type.
  explicit YamlFile(std::string path);
  // Parses `text` that came from `path` (a name for messages only).
  YamlFile(std::string path, const std::string& text);

  const std::string& path() const { return path_; }
  const YamlValue& root() const { return root_; }

  [[noreturn]] void fail(const YamlValue& at, const std::string& reason) const;

  // The entries of mapping `map` in file order; fails if it is not a mapping or a key repeats.
  std::vector<YamlValue> entries(const YamlValue& map) const;
  // Entry `key` of mapping `map`: find gives nullopt, require fails on the map's line, if missing.
  std::optional<YamlValue> find(const YamlValue& map, const std::string& key) const;
  YamlValue require(const YamlValue& map, const std::string& key) const;
  // The elements of a sequence; fails if `value` is not one.
  std::vector<YamlValue> elements(const YamlValue& value) const;

  std::string as_string(const YamlValue& value) const;          // a scalar
  double as_double(const YamlValue& value) const;               // a finite number
  double as_positive(const YamlValue& value) const;             // a finite number > 0
  int as_int(const YamlValue& value) const;                     // an integer
  int as_positive_int(const YamlValue& value) const;            // an integer > 0
  std::vector<double> as_doubles(const YamlValue& value) const; // a sequence of finite numbers
  // A 4x4 rigid transform as a sequence of 4 rows of 4 numbers: orthonormal rotation (det +1)
  // within 1e-6 and last row (0, 0, 0, 1).
  Eigen::Matrix4d as_transform(const YamlValue& value) const;

 private:
  void parse(const std::string& text);

  std::string path_;
  YamlValue root_;
};

}  // namespace vic
