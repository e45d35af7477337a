// format_yaml_double must give text that YAML 1.1 readers (PyYAML, Kalibr) take for a float, and that
// parses back to the same double.
#include <gtest/gtest.h>

#include <charconv>
#include <regex>

#include "io/number_format.hpp"

namespace {

// YAML 1.1's float pattern (yaml.org/type/float.html), base-10 form.
const std::regex kYaml11Float(R"([-+]?([0-9][0-9_]*)?\.[0-9.]*([eE][-+][0-9]+)?)");

TEST(NumberFormat, YamlDoublesAreYaml11FloatsAndRoundTrip) {
  for (double value : {200.0, 0.5, 1e-05, -3.0e-3, 1.9393e-05, 1e+20, 2.5e-300, 0.0, -7.0, 123456789.0}) {
    const std::string text = vic::format_yaml_double(value);
    EXPECT_TRUE(std::regex_match(text, kYaml11Float)) << text;
    double back = 0.0;
    const auto r = std::from_chars(text.data(), text.data() + text.size(), back);
    EXPECT_EQ(r.ptr, text.data() + text.size()) << text;
    EXPECT_EQ(back, value) << text;
  }
  EXPECT_EQ(vic::format_yaml_double(1e-05), "1.0e-05");
  EXPECT_EQ(vic::format_yaml_double(200.0), "200.0");
}

}  // namespace
