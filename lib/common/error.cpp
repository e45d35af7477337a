#include "common/error.hpp"

namespace vic {

std::string location_prefix(const std::string& file, long line) {
  if (file.empty()) return {};
  if (line <= 0) return file + ": ";
  return file + ":" + std::to_string(line) + ": ";
}

void throw_bad_input(const std::string& file, long line, const std::string& reason) {
  throw Error(VIC_ERROR_BAD_INPUT, location_prefix(file, line) + reason);
}

}  // namespace vic
