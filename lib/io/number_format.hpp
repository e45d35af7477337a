// Shortest round-trip text for numbers (std::to_chars): parsing the text with std::from_chars gives
// back the same double bit for bit, so every file vic writes reloads to the same values.
#pragma once

#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>

namespace vic {

inline void append_double(std::string& out, double value) {
  char buffer[32];
  const std::to_chars_result r = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out.append(buffer, r.ptr);
}

inline void append_int(std::string& out, int64_t value) {
  char buffer[24];
  const std::to_chars_result r = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out.append(buffer, r.ptr);
}

inline std::string format_double(double value) {
  std::string text;
  append_double(text, value);
  return text;
}

// As format_double, but the mantissa always has a decimal point ("200.0", "1.0e-05"), as Kalibr's
// YAML files spell numbers: YAML 1.1 readers (PyYAML, which Kalibr uses) take "1e-05" for a string.
inline std::string format_yaml_double(double value) {
  std::string text = format_double(value);
  if (!std::isfinite(value) || text.find('.') != std::string::npos) return text;
  const std::string::size_type e = text.find('e');
  if (e == std::string::npos) return text + ".0";
  return text.insert(e, ".0");
}

}  // namespace vic
