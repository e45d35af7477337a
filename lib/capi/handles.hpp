// The opaque handles of vic.h: each wraps one engine object and the message of its last failed call.
#pragma once

#include <mutex>
#include <string>
#include <utility>

#include "capi/guard.hpp"
#include "estimate/calibrate.hpp"
#include "estimate/result.hpp"
#include "models/dataset.hpp"

struct vic_dataset {
  vic::Dataset dataset;
  vic::capi::ErrorSlot error;
};

struct vic_result {
  explicit vic_result(vic::CalibrationResult r) : result(std::move(r)) {}
  vic::CalibrationResult result;
  vic::capi::ErrorSlot error;
  // The result JSON, built on first use by vic_result_json (once, even from concurrent readers).
  mutable std::once_flag json_once;
  mutable std::string json;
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

}  // namespace vic::capi
