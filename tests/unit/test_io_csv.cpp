// The CSV reader: fields, comments, line numbers, number parsing and its messages.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>

#include "io/csv.hpp"
#include "io/number_format.hpp"
#include "test_io_util.hpp"

namespace vic::test {
namespace {

class Csv : public IoTest {};

TEST_F(Csv, SplitsFieldsAndCountsLines) {
  CsvReader csv(write("a.csv", "# header\n1,2.5,abc\n# a comment\n 4 , x y ,\n"));
  ASSERT_TRUE(csv.next_row());
  EXPECT_EQ(csv.line(), 2);
  ASSERT_EQ(csv.num_fields(), 3u);
  EXPECT_EQ(csv.get_int64(0, "a"), 1);
  EXPECT_EQ(csv.get_double(1, "b"), 2.5);
  EXPECT_EQ(csv.field(2), "abc");
  ASSERT_TRUE(csv.next_row());
  EXPECT_EQ(csv.line(), 4);
  ASSERT_EQ(csv.num_fields(), 3u);
  EXPECT_EQ(csv.get_int32(0, "a"), 4);
  EXPECT_EQ(csv.field(1), "x y");
  EXPECT_EQ(csv.field(2), "");
  EXPECT_FALSE(csv.next_row());
}

TEST_F(Csv, LastLineWithoutNewline) {
  CsvReader csv(write("a.csv", "1,2\n3,4"));
  ASSERT_TRUE(csv.next_row());
  ASSERT_TRUE(csv.next_row());
  EXPECT_EQ(csv.line(), 2);
  EXPECT_EQ(csv.get_double(1, "b"), 4.0);
  EXPECT_FALSE(csv.next_row());
}

TEST_F(Csv, EmptyFileHasNoRows) {
  CsvReader csv(write("a.csv", ""));
  EXPECT_FALSE(csv.next_row());
}

TEST_F(Csv, ShortestRoundTripTextParsesBackExactly) {
  const double values[] = {0.1, 1.0 / 3.0, -2.2250738585072014e-308, 1.7976931348623157e308, 4.9e-324, 9.81, -0.0};
  std::string text;
  for (const double v : values) {
    append_double(text, v);
    text += '\n';
  }
  CsvReader csv(write("a.csv", text));
  for (const double v : values) {
    ASSERT_TRUE(csv.next_row());
    const double parsed = csv.get_double(0, "v");
    EXPECT_EQ(std::memcmp(&parsed, &v, sizeof(v)), 0) << v;
  }
}

TEST_F(Csv, Int64TimestampsAtFullRange) {
  CsvReader csv(write("a.csv", "9223372036854775807\n-5\n"));
  ASSERT_TRUE(csv.next_row());
  EXPECT_EQ(csv.get_timestamp_ns(0), INT64_MAX);
  ASSERT_TRUE(csv.next_row());
  EXPECT_EQ(csv.get_timestamp_ns(0), -5);
}

TEST_F(Csv, MessagesNameFileLineAndColumn) {
  const std::string file = write("a.csv", "#h\n1,2\n3,x\n");
  CsvReader csv(file);
  ASSERT_TRUE(csv.next_row());
  ASSERT_TRUE(csv.next_row());
  expect_bad_input([&] { csv.get_double(1, "w_x"); }, file + ":3: ", "w_x: non-numeric value 'x'");
  expect_bad_input([&] { csv.require_fields(3, "a,b,c"); }, file + ":3: ", "expected 3 columns (a,b,c), got 2");
}

TEST_F(Csv, Int32Overflow) {
  const std::string file = write("a.csv", "3000000000\n");
  CsvReader csv(file);
  ASSERT_TRUE(csv.next_row());
  expect_bad_input([&] { csv.get_int32(0, "point_id"); }, file + ":1: ", "point_id");
}

TEST_F(Csv, Int64Overflow) {
  const std::string file = write("a.csv", "92233720368547758070\n");
  CsvReader csv(file);
  ASSERT_TRUE(csv.next_row());
  expect_bad_input([&] { csv.get_timestamp_ns(0); }, file + ":1: ", "not an int64 nanosecond count");
}

TEST_F(Csv, MissingFile) {
  const std::string file = path("missing.csv");
  expect_bad_input([&] { CsvReader csv(file); }, file + ": ", "no such file");
}

TEST_F(Csv, FolderInsteadOfFile) {
  const std::string folder = path("");
  expect_bad_input([&] { CsvReader csv(folder); }, folder + ": ", "cannot read");
}

}  // namespace
}  // namespace vic::test
