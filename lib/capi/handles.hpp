// The opaque handles of vic.h: each wraps one engine object and the message of its last failed call.
#pragma once

#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "capi/guard.hpp"
#include "estimate/calibrate.hpp"
#include "estimate/result.hpp"
#include "models/dataset.hpp"

struct vic_dataset {
  vic::Dataset dataset;
  vic::capi::ErrorSlot error;
};

namespace vic::capi {

// One quality gate checked on a result (vic_result_check_gate), reported in its JSON "gates".
struct GateCheck {
  std::string name;
  double limit = 0.0;
  double actual = 0.0;
  bool passed = false;
};

}  // namespace vic::capi

struct vic_result {
  explicit vic_result(vic::CalibrationResult r) : result(std::move(r)) {}
  vic::CalibrationResult result;
  vic::capi::ErrorSlot error;
  std::vector<vic::capi::GateCheck> gates;  // in the order first checked, one per name
  // The result JSON, built by vic_result_json when missing or stale (a gate was checked since); the
  // texts built before stay alive (vic.h: a returned string is valid until the result is destroyed).
  mutable std::mutex json_mutex;
  mutable std::vector<std::unique_ptr<const std::string>> json_texts;
  mutable bool json_stale = true;
};

struct vic_calibrator {
  vic_backend backend = VIC_BACKEND_BATCH_ML;
  vic::CalibrationOptions options;
  vic::capi::ErrorSlot error;
};

namespace vic::capi {

// The slot of a handle that may be NULL (a NULL handle records in the thread-local slot only).
template <class Handle>
const ErrorSlot* slot_of(const Handle* handle) {
  return handle == nullptr ? nullptr : &handle->error;
}

// A handle's text (JSON, YAML) built on first use, once even from concurrent readers, and kept
// until the handle is destroyed (vic.h: a returned string is valid that long).
class LazyText {
 public:
  template <class Build>
  const std::string& get(Build&& build) const {
    std::call_once(once_, [&] { text_ = build(); });
    return text_;
  }

 private:
  mutable std::once_flag once_;
  mutable std::string text_;
};

// A getter's optional out-parameter: written unless NULL.
template <class T>
void set_optional(T* out, const T& value) {
  if (out != nullptr) *out = value;
}

}  // namespace vic::capi
