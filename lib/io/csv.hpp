// A line-oriented CSV reader for the EuRoC/ASL files: one read of the whole file, fields as views
// into it (no allocation per field or row), numbers by std::from_chars, and line numbers for the
// "FILE:LINE: reason" messages of every malformed row.
//
// Accepted layout: lines starting with '#' are comments (the header); fields are separated by ',',
// with optional spaces or tabs around them; "\r\n" line ends are accepted; empty lines may end the
// file but not interrupt the data. No quoting (the EuRoC files have none).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace vic {

class CsvReader {
 public:
  // Reads the file at `path` in one go. Throws vic::Error(VIC_ERROR_BAD_INPUT, "PATH: reason") if it
  // cannot be opened or read.
  explicit CsvReader(std::string path);

  // Advances to the next data row and splits it into fields; false at the end of the file.
  bool next_row();

  const std::string& path() const { return path_; }
  long line() const { return line_; }  // 1-based line of the current row (0 before the first)
  size_t num_fields() const { return fields_.size(); }
  std::string_view field(size_t i) const { return fields_[i]; }

  // Fails unless the row has exactly `n` fields; `columns` names them ("timestamp,point_id,...").
  void require_fields(size_t n, const char* columns) const;
  // Field i as a finite double / an int64 / an int32; `name` names the column in messages.
  double get_double(size_t i, const char* name) const;
  int64_t get_int64(size_t i, const char* name) const;
  int32_t get_int32(size_t i, const char* name) const;
  // Field i as an int64 nanosecond timestamp; recognises timestamps written in seconds.
  int64_t get_timestamp_ns(size_t i) const;

  // Throws vic::Error(VIC_ERROR_BAD_INPUT, "PATH:LINE: reason") for the current row.
  [[noreturn]] void fail(const std::string& reason) const;

 private:
  std::string path_;
  std::string text_;
  size_t position_ = 0;  // start of the next unread line in text_
  long line_ = 0;
  std::vector<std::string_view> fields_;  // reused: its capacity survives from row to row
  mutable std::string_view last_timestamp_text_;  // the last stamp parsed (a view into text_)
  mutable int64_t last_timestamp_ns_ = 0;
};

}  // namespace vic
