// Quality gates on a result (vic.h "Quality gates"): each compares one figure of the result with a
// limit, and the check is recorded in the result for its JSON "gates" array.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "capi/handles.hpp"

using vic::capi::guard;
using vic::capi::require_non_null;
using vic::capi::slot_of;
using vic::capi::throw_invalid_argument;

namespace {

enum class Bound { kAtMost, kAtLeast };

struct Gate {
  const char* name;
  Bound bound;
  bool non_negative_limit;  // the limit of a sigma, RMS or cost cannot be negative
  double (*figure)(const vic::CalibrationResult& r);
};

// The largest (largest = true) or the smallest of f(camera) over the cameras; 0 without cameras.
template <class F>
double over_cameras(const vic::CalibrationResult& r, F&& f, bool largest) {
  if (r.cameras.empty()) return 0.0;
  double value = largest ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
  for (const vic::CameraCalibration& c : r.cameras) value = largest ? std::max(value, f(c)) : std::min(value, f(c));
  return value;
}

const Gate kGates[] = {
    {"max_sigma_translation_m", Bound::kAtMost, true,
     [](const vic::CalibrationResult& r) {
       return over_cameras(r, [](const vic::CameraCalibration& c) { return c.sigma_translation_m.maxCoeff(); }, true);
     }},
    {"max_sigma_rotation_rad", Bound::kAtMost, true,
     [](const vic::CalibrationResult& r) {
       return over_cameras(r, [](const vic::CameraCalibration& c) { return c.sigma_rotation_rad.maxCoeff(); }, true);
     }},
    {"max_sigma_timeshift_s", Bound::kAtMost, true,
     [](const vic::CalibrationResult& r) {
       return over_cameras(r, [](const vic::CameraCalibration& c) { return c.sigma_timeshift_s; }, true);
     }},
    {"max_reprojection_rms_px", Bound::kAtMost, true,
     [](const vic::CalibrationResult& r) { return r.reprojection_rms_px; }},
    {"max_normalized_cost", Bound::kAtMost, true, [](const vic::CalibrationResult& r) { return r.normalized_cost; }},
    {"min_timeshift_s", Bound::kAtLeast, false,
     [](const vic::CalibrationResult& r) {
       return over_cameras(r, [](const vic::CameraCalibration& c) { return c.timeshift_cam_imu; }, false);
     }},
    {"max_timeshift_s", Bound::kAtMost, false,
     [](const vic::CalibrationResult& r) {
       return over_cameras(r, [](const vic::CameraCalibration& c) { return c.timeshift_cam_imu; }, true);
     }},
    {"require_converged", Bound::kAtLeast, true,
     [](const vic::CalibrationResult& r) { return r.converged ? 1.0 : 0.0; }},
};
constexpr size_t kNumGates = sizeof(kGates) / sizeof(kGates[0]);

const Gate& gate_of(const char* function, const char* name) {
  require_non_null(function, name, "name");
  std::string known;
  for (const Gate& gate : kGates) {
    if (std::string(name) == gate.name) return gate;
    known += (known.empty() ? "" : ", ") + std::string(gate.name);
  }
  throw_invalid_argument(function, std::string("unknown gate '") + name + "' (expected one of " + known + ")");
}

void require_limit(const char* function, const Gate& gate, double value) {
  const std::string where = std::string("gate ") + gate.name + ": limit " + std::to_string(value);
  if (!std::isfinite(value)) throw_invalid_argument(function, where + " is not finite");
  if (gate.non_negative_limit && value < 0.0) throw_invalid_argument(function, where + " must be >= 0");
  if (std::string(gate.name) == "require_converged" && value != 0.0 && value != 1.0) {
    throw_invalid_argument(function, where + " must be 0 or 1");
  }
}

}  // namespace

extern "C" {

size_t vic_gate_count(void) { return kNumGates; }

const char* vic_gate_name(size_t index) { return index < kNumGates ? kGates[index].name : nullptr; }

vic_status vic_gate_validate(const char* name, double value) {
  return guard(nullptr, __func__, [&](const char* fn) { require_limit(fn, gate_of(fn, name), value); });
}

vic_status vic_result_check_gate(vic_result* result, const char* name, double value, int* passed, double* actual) {
  return guard(slot_of(result), __func__, [&](const char* fn) {
    require_non_null(fn, result, "result");
    const Gate& gate = gate_of(fn, name);
    require_limit(fn, gate, value);
    vic::capi::GateCheck check;
    check.name = gate.name;
    check.limit = value;
    check.actual = gate.figure(result->result);
    check.passed = gate.bound == Bound::kAtMost ? check.actual <= value : check.actual >= value;
    {
      const std::lock_guard<std::mutex> lock(result->json_mutex);
      const auto same = std::find_if(result->gates.begin(), result->gates.end(),
                                     [&](const vic::capi::GateCheck& g) { return g.name == check.name; });
      if (same != result->gates.end()) {
        *same = check;
      } else {
        result->gates.push_back(check);
      }
      result->json_stale = true;
    }
    if (passed != nullptr) *passed = check.passed ? 1 : 0;
    if (actual != nullptr) *actual = check.actual;
  });
}

}  // extern "C"
