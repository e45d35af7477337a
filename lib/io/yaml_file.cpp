#include "io/yaml_file.hpp"

#include <Eigen/LU>
#include <charconv>
#include <cmath>
#include <limits>

#include "common/error.hpp"
#include "io/input_file.hpp"

namespace vic {
namespace {

long line_of(const YAML::Node& node, long fallback) {
  const int line = node.Mark().line;
  return line >= 0 ? line + 1 : fallback;
}

template <typename T>
bool parse_whole(const std::string& s, T* value) {
  if (s.empty()) return false;
  const char* first = s.data();
  if (s.size() > 1 && *first == '+' && s[1] != '-') ++first;
  const std::from_chars_result r = std::from_chars(first, s.data() + s.size(), *value);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

}  // namespace

YamlFile::YamlFile(std::string path) : path_(std::move(path)) { parse(read_input_file(path_)); }

YamlFile::YamlFile(std::string path, const std::string& text) : path_(std::move(path)) { parse(text); }

void YamlFile::parse(const std::string& text) {
  try {
    root_.node = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw_bad_input(path_, e.mark.line + 1, "YAML syntax error: " + e.msg);
  }
  root_.line = line_of(root_.node, 1);
  if (!root_.node.IsMap()) {
    fail(root_, root_.node.IsNull() ? "the file is empty; expected a YAML mapping"
                                    : "expected a YAML mapping of keys to values");
  }
}

void YamlFile::fail(const YamlValue& at, const std::string& reason) const {
  throw_bad_input(path_, at.line, at.name.empty() ? reason : at.name + ": " + reason);
}

std::vector<YamlValue> YamlFile::entries(const YamlValue& map) const {
  if (!map.node.IsMap()) fail(map, "expected a mapping of keys to values");
  std::vector<YamlValue> result;
  for (YAML::const_iterator it = map.node.begin(); it != map.node.end(); ++it) {
    YamlValue entry;
    entry.name = (map.name.empty() ? "" : map.name + ".") + it->first.Scalar();
    entry.node = it->second;
    entry.line = line_of(it->first, map.line);
    for (const YamlValue& earlier : result) {
      if (earlier.name == entry.name) {
        fail(entry, "duplicate key (first on line " + std::to_string(earlier.line) + ")");
      }
    }
    result.push_back(std::move(entry));
  }
  return result;
}

std::optional<YamlValue> YamlFile::find(const YamlValue& map, const std::string& key) const {
  const std::string name = map.name.empty() ? key : map.name + "." + key;
  for (YamlValue& entry : entries(map)) {
    if (entry.name == name) return std::move(entry);
  }
  return std::nullopt;
}

YamlValue YamlFile::require(const YamlValue& map, const std::string& key) const {
  std::optional<YamlValue> entry = find(map, key);
  if (!entry) fail(map, "missing key '" + key + "'");
  return std::move(*entry);
}

std::vector<YamlValue> YamlFile::elements(const YamlValue& value) const {
  if (!value.node.IsSequence()) fail(value, "expected a sequence [a, b, ...]");
  std::vector<YamlValue> result;
  result.reserve(value.node.size());
  for (size_t i = 0; i < value.node.size(); ++i) {
    YamlValue element;
    element.name = value.name + "[" + std::to_string(i) + "]";
    element.node = value.node[i];
    element.line = line_of(element.node, value.line);
    result.push_back(std::move(element));
  }
  return result;
}

std::string YamlFile::as_string(const YamlValue& value) const {
  if (!value.node.IsScalar()) fail(value, "expected a single value");
  return value.node.Scalar();
}

double YamlFile::as_double(const YamlValue& value) const {
  const std::string text = as_string(value);
  double number = 0.0;
  if (!parse_whole(text, &number) || !std::isfinite(number)) {
    fail(value, "expected a finite number, got '" + text + "'");
  }
  return number;
}

double YamlFile::as_positive(const YamlValue& value) const {
  const double number = as_double(value);
  if (!(number > 0.0)) fail(value, "must be positive, got " + as_string(value));
  return number;
}

int YamlFile::as_int(const YamlValue& value) const {
  const std::string text = as_string(value);
  int number = 0;
  if (!parse_whole(text, &number)) fail(value, "expected an integer, got '" + text + "'");
  return number;
}

int YamlFile::as_positive_int(const YamlValue& value) const {
  const int number = as_int(value);
  if (number <= 0) fail(value, "must be positive, got " + std::to_string(number));
  return number;
}

std::vector<double> YamlFile::as_doubles(const YamlValue& value) const {
  std::vector<double> numbers;
  for (const YamlValue& element : elements(value)) numbers.push_back(as_double(element));
  return numbers;
}

Eigen::Matrix4d YamlFile::as_transform(const YamlValue& value) const {
  const std::vector<YamlValue> rows = elements(value);
  if (rows.size() != 4) fail(value, "expected 4 rows of a 4x4 transform, got " + std::to_string(rows.size()));
  Eigen::Matrix4d T;
  for (int r = 0; r < 4; ++r) {
    const std::vector<double> row = as_doubles(rows[r]);
    if (row.size() != 4) fail(rows[r], "expected 4 numbers, got " + std::to_string(row.size()));
    for (int c = 0; c < 4; ++c) T(r, c) = row[c];
  }
  if (T.row(3) != Eigen::RowVector4d(0, 0, 0, 1)) fail(rows[3], "the last row must be [0, 0, 0, 1]");
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  const double orthonormality_error = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (orthonormality_error > 1e-6 || R.determinant() < 0.0) {
    fail(value, "the rotation block is not a rotation matrix (|R^T R - I| = " +
                    std::to_string(orthonormality_error) + ", det = " + std::to_string(R.determinant()) + ")");
  }
  return T;
}

}  // namespace vic
