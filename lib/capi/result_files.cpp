// The result JSON / YAML of vic.h (lib/io/result_json), cached in the handle and written atomically.
#include <string>

#include "capi/handles.hpp"
#include "io/atomic_file.hpp"
#include "io/result_json.hpp"

using vic::capi::guard;
using vic::capi::require_non_null;
using vic::capi::slot_of;
using vic::capi::throw_invalid_argument;

namespace {

// The result's JSON text, built once per handle (std::call_once retries if building threw).
const std::string& json_of(const vic_result* result) {
  std::call_once(result->json_once, [&] { result->json = vic::result_to_json(result->result).dump(2); });
  return result->json;
}

void require_path(const char* function, const char* path) {
  require_non_null(function, path, "path");
  if (path[0] == '\0') throw_invalid_argument(function, "path is empty");
}

}  // namespace

extern "C" {

const char* vic_result_json(const vic_result* result) {
  const char* json = nullptr;
  (void)guard(slot_of(result), __func__, [&](const char* fn) {
    require_non_null(fn, result, "result");
    json = json_of(result).c_str();
  });
  return json;
}

vic_status vic_result_write_json(const vic_result* result, const char* path) {
  return guard(slot_of(result), __func__, [&](const char* fn) {
    require_non_null(fn, result, "result");
    require_path(fn, path);
    vic::write_file_atomic(path, json_of(result) + "\n");
  });
}

vic_status vic_result_write_yaml(const vic_result* result, const char* path) {
  return guard(slot_of(result), __func__, [&](const char* fn) {
    require_non_null(fn, result, "result");
    require_path(fn, path);
    vic::write_file_atomic(path, vic::result_to_yaml(result->result));
  });
}

}  // extern "C"
