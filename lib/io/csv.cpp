#include "io/csv.hpp"

#include <charconv>
#include <cmath>
#include <cstring>

#include "common/error.hpp"
#include "io/input_file.hpp"

namespace vic {
namespace {

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
  return s;
}

bool only_blank_from(const std::string& text, size_t position) {
  for (size_t i = position; i < text.size(); ++i) {
    if (!is_blank(text[i]) && text[i] != '\n') return false;
  }
  return true;
}

// Parses all of `s` as T; false if s is empty, not a number of type T, or has trailing characters.
template <typename T>
bool parse_whole(std::string_view s, T* value) {
  if (s.empty()) return false;
  const char* first = s.data();
  // from_chars rejects a leading '+', which some writers emit.
  if (s.size() > 1 && *first == '+' && s[1] != '-') ++first;
  const std::from_chars_result r = std::from_chars(first, s.data() + s.size(), *value);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

std::string quoted(std::string_view s) { return "'" + std::string(s) + "'"; }

}  // namespace

CsvReader::CsvReader(std::string path) : path_(std::move(path)), text_(read_input_file(path_)) {
  fields_.reserve(8);
}

bool CsvReader::next_row() {
  const char* const text_end = text_.data() + text_.size();
  while (position_ < text_.size()) {
    const char* p = text_.data() + position_;
    const char* line_end = static_cast<const char*>(std::memchr(p, '\n', text_end - p));
    if (line_end == nullptr) line_end = text_end;
    position_ = static_cast<size_t>(line_end - text_.data()) + (line_end < text_end ? 1 : 0);
    ++line_;
    while (p < line_end && is_blank(*p)) ++p;
    if (p == line_end) {
      if (only_blank_from(text_, position_)) {
        position_ = text_.size();
        return false;
      }
      fail("empty line inside the data");
    }
    if (*p == '#') continue;
    fields_.clear();
    for (;;) {
      const char* comma = static_cast<const char*>(std::memchr(p, ',', line_end - p));
      const char* field_end = comma != nullptr ? comma : line_end;
      fields_.push_back(trim(std::string_view(p, static_cast<size_t>(field_end - p))));
      if (comma == nullptr) break;
      p = comma + 1;
    }
    return true;
  }
  return false;
}

void CsvReader::require_fields(size_t n, const char* columns) const {
  if (fields_.size() != n) {
    fail("expected " + std::to_string(n) + " columns (" + columns + "), got " +
         std::to_string(fields_.size()));
  }
}

double CsvReader::get_double(size_t i, const char* name) const {
  double value = 0.0;
  if (!parse_whole(fields_[i], &value)) {
    fail(std::string(name) + ": non-numeric value " + quoted(fields_[i]));
  }
  if (!std::isfinite(value)) fail(std::string(name) + ": value " + quoted(fields_[i]) + " is not finite");
  return value;
}

int64_t CsvReader::get_int64(size_t i, const char* name) const {
  int64_t value = 0;
  if (!parse_whole(fields_[i], &value)) {
    fail(std::string(name) + ": expected an integer, got " + quoted(fields_[i]));
  }
  return value;
}

int32_t CsvReader::get_int32(size_t i, const char* name) const {
  int32_t value = 0;
  if (!parse_whole(fields_[i], &value)) {
    fail(std::string(name) + ": expected a 32-bit integer, got " + quoted(fields_[i]));
  }
  return value;
}

int64_t CsvReader::get_timestamp_ns(size_t i) const {
  // Consecutive rows often repeat a stamp (corners.csv: every row of a frame); reuse its value.
  if (fields_[i] == last_timestamp_text_ && !last_timestamp_text_.empty()) return last_timestamp_ns_;
  int64_t t_ns = 0;
  if (parse_whole(fields_[i], &t_ns)) {
    last_timestamp_text_ = fields_[i];
    last_timestamp_ns_ = t_ns;
    return t_ns;
  }
  double value = 0.0;
  if (!parse_whole(fields_[i], &value)) {
    const char* hint = line_ == 1 ? " (a header line must start with '#')" : "";
    fail("timestamp: non-numeric value " + quoted(fields_[i]) + hint);
  }
  if (std::isfinite(value) && std::abs(value) < 1e12) {
    // 1e12 ns is 17 minutes after the epoch; a non-integer below it is a time in seconds.
    fail("timestamp " + quoted(fields_[i]) + ": timestamps look like seconds; expected int64 nanoseconds");
  }
  fail("timestamp " + quoted(fields_[i]) + " is not an int64 nanosecond count");
}

void CsvReader::fail(const std::string& reason) const { throw_bad_input(path_, line_, reason); }

}  // namespace vic
