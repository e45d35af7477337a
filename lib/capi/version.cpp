// Version and status strings of the C ABI.
#include "vic/vic.h"

#define VIC_STR2(x) #x
#define VIC_STR(x) VIC_STR2(x)

extern "C" {

unsigned vic_version_number(void) { return VIC_VERSION_NUMBER; }

const char* vic_version_string(void) {
  return VIC_STR(VIC_VERSION_MAJOR) "." VIC_STR(VIC_VERSION_MINOR) "." VIC_STR(VIC_VERSION_PATCH);
}

const char* vic_status_string(vic_status status) {
  switch (status) {
    case VIC_OK: return "ok";
    case VIC_ERROR_INVALID_ARGUMENT: return "invalid argument";
    case VIC_ERROR_BAD_INPUT: return "bad input";
    case VIC_ERROR_IO: return "i/o error";
    case VIC_ERROR_NOT_OBSERVABLE: return "not observable";
    case VIC_ERROR_DIVERGED: return "diverged";
    case VIC_ERROR_NOT_IMPLEMENTED: return "not implemented";
    case VIC_ERROR_OUT_OF_MEMORY: return "out of memory";
    case VIC_ERROR_INTERNAL: return "internal error";
  }
  return "unknown status";
}

}  // extern "C"
