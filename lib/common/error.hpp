// The engine's one exception type. It carries a vic_status code; lib/capi turns it into a status and
// a per-handle message, so no exception ever crosses the C ABI.
#pragma once

#include <stdexcept>
#include <string>

#include "vic/vic.h"

namespace vic {

class Error : public std::runtime_error {
 public:
  Error(vic_status status, const std::string& message) : std::runtime_error(message), status_(status) {}
  vic_status status() const noexcept { return status_; }

 private:
  vic_status status_;
};

// Malformed input: the message is "FILE:LINE: reason" (LINE omitted when <= 0; FILE omitted when empty).
[[noreturn]] void throw_bad_input(const std::string& file, long line, const std::string& reason);

// "FILE:LINE: " prefix used by every bad-input message.
std::string location_prefix(const std::string& file, long line);

}  // namespace vic
