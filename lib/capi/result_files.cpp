// The result JSON / YAML of vic.h (lib/io/result_json) with the gates checked on the result, cached
// in the handle and written atomically.
#include <memory>
#include <string>

#include "capi/handles.hpp"
#include "io/atomic_file.hpp"
#include "io/kalibr_out.hpp"
#include "io/result_json.hpp"

using vic::capi::guard;
using vic::capi::require_non_null;
using vic::capi::slot_of;
using vic::capi::throw_invalid_argument;

namespace {

// The result object with its "gates" array (when a gate was checked). Caller holds json_mutex.
nlohmann::json object_of(const vic_result* result) {
  nlohmann::json j = vic::result_to_json(result->result);
  if (!result->gates.empty()) {
    nlohmann::json gates = nlohmann::json::array();
    for (const vic::capi::GateCheck& g : result->gates) {
      gates.push_back({{"name", g.name}, {"limit", g.limit}, {"actual", g.actual}, {"passed", g.passed}});
    }
    j["gates"] = std::move(gates);
  }
  return j;
}

// The result's JSON text, rebuilt when a gate was checked since the last build; earlier texts stay
// alive with the handle.
const std::string& json_of(const vic_result* result) {
  const std::lock_guard<std::mutex> lock(result->json_mutex);
  if (result->json_stale || result->json_texts.empty()) {
    result->json_texts.push_back(std::make_unique<const std::string>(object_of(result).dump(2)));
    result->json_stale = false;
  }
  return *result->json_texts.back();
}

std::string yaml_of(const vic_result* result) {
  const std::lock_guard<std::mutex> lock(result->json_mutex);
  return vic::json_to_yaml(object_of(result));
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
    vic::write_file_atomic(path, yaml_of(result));
  });
}

vic_status vic_result_write_kalibr(const vic_result* result, const vic_dataset* dataset, const char* dir) {
  return guard(slot_of(result), __func__, [&](const char* fn) {
    require_non_null(fn, result, "result");
    require_non_null(fn, dataset, "dataset");
    require_path(fn, dir);
    vic::write_kalibr_outputs(result->result, dataset->dataset, dir);
  });
}

}  // extern "C"
