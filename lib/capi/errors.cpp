// Error slots of the C ABI: per-handle messages and the thread-local message of vic_last_errmsg().
#include <string>

#include "capi/guard.hpp"

namespace vic::capi {
namespace {

// Stores a + b + c in `target`; returns false if memory ran out.
bool assign(std::string* target, const char* a, const char* b, const char* c) noexcept {
  try {
    target->assign(a);
    target->append(b);
    target->append(c);
    return true;
  } catch (...) {
    return false;
  }
}

struct ThreadSlot {
  std::string message;
  bool out_of_memory = false;
};
thread_local ThreadSlot thread_slot;

}  // namespace

void ErrorSlot::set(const char* a, const char* b, const char* c) const noexcept {
  std::lock_guard<std::mutex> lock(mutex_);
  out_of_memory_ = !assign(&message_, a, b, c);
}

const char* ErrorSlot::get() const noexcept {
  std::lock_guard<std::mutex> lock(mutex_);
  return out_of_memory_ ? "out of memory" : message_.c_str();
}

void record_error(const ErrorSlot* slot, const char* a, const char* b, const char* c) noexcept {
  if (slot != nullptr) slot->set(a, b, c);
  thread_slot.out_of_memory = !assign(&thread_slot.message, a, b, c);
}

const char* thread_errmsg() noexcept {
  return thread_slot.out_of_memory ? "out of memory" : thread_slot.message.c_str();
}

void throw_invalid_argument(const char* function, const std::string& reason) {
  throw Error(VIC_ERROR_INVALID_ARGUMENT, std::string(function) + ": " + reason);
}

void require_index(const char* function, size_t index, size_t count, const char* name) {
  if (index >= count) {
    throw_invalid_argument(function, std::string(name) + " " + std::to_string(index) +
                                         " is out of range (count " + std::to_string(count) + ")");
  }
}

}  // namespace vic::capi

extern "C" const char* vic_last_errmsg(void) { return vic::capi::thread_errmsg(); }
