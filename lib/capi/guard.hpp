// The C ABI's error handling: every extern "C" function runs its body through guard(), which catches
// every exception, turns it into a vic_status and records its one-line message in the handle's slot
// (when there is a handle) and in this thread's slot read by vic_last_errmsg().
#pragma once

#include <mutex>
#include <new>
#include <string>

#include "common/error.hpp"
#include "vic/vic.h"

namespace vic::capi {

// A handle's last error message. Failing calls on a const handle record here too, so the slot is
// mutable and locked (concurrent read-only calls stay free of data races).
class ErrorSlot {
 public:
  void set(const char* a, const char* b, const char* c) const noexcept;
  // Valid until the next failing call on the handle.
  const char* get() const noexcept;

 private:
  mutable std::mutex mutex_;
  mutable std::string message_;
  mutable bool out_of_memory_ = false;  // the message could not be stored
};

// Records a failure's message, a + b + c, in `slot` (may be nullptr) and in the thread-local slot.
// Never throws: when memory runs out the slots report "out of memory".
void record_error(const ErrorSlot* slot, const char* a, const char* b, const char* c) noexcept;
// The thread-local slot's message ("" if no call on this thread failed).
const char* thread_errmsg() noexcept;

// Runs body(function) (function: the C function's name, for messages) and returns VIC_OK, or the
// status of the exception it threw: vic::Error -> its status; std::bad_alloc ->
// VIC_ERROR_OUT_OF_MEMORY; any other exception -> VIC_ERROR_INTERNAL with what(). Nothing escapes.
template <class Body>
vic_status guard(const ErrorSlot* slot, const char* function, Body&& body) noexcept {
  try {
    body(function);
    return VIC_OK;
  } catch (const vic::Error& e) {
    record_error(slot, "", "", e.what());
    return e.status() == VIC_OK ? VIC_ERROR_INTERNAL : e.status();
  } catch (const std::bad_alloc&) {
    record_error(slot, function, ": ", "out of memory");
    return VIC_ERROR_OUT_OF_MEMORY;
  } catch (const std::exception& e) {
    record_error(slot, function, ": internal error: ", e.what());
    return VIC_ERROR_INTERNAL;
  } catch (...) {
    record_error(slot, function, ": internal error: ", "unknown exception");
    return VIC_ERROR_INTERNAL;
  }
}

// Argument checks; each throws vic::Error(VIC_ERROR_INVALID_ARGUMENT, "FUNCTION: reason").
[[noreturn]] void throw_invalid_argument(const char* function, const std::string& reason);
inline void require_non_null(const char* function, const void* pointer, const char* name) {
  if (pointer == nullptr) throw_invalid_argument(function, std::string(name) + " is NULL");
}
void require_index(const char* function, size_t index, size_t count, const char* name);

// Runs f(); an engine error it throws is rethrown with "context: " before its message (engine
// validators report a bare reason, e.g. make_camera and Target::validate).
template <class F>
auto in_context(const std::string& context, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const vic::Error& e) {
    throw vic::Error(e.status(), context + ": " + e.what());
  }
}

}  // namespace vic::capi
