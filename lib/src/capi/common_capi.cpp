// C API: status names and the library version.
#include "cheetahrpc/common.h"

extern "C" {

CHEETAH_API const char* cheetah_status_string(cheetah_status status) {
  switch (status) {
    case CHEETAH_OK: return "ok";
    case CHEETAH_ERR_NULL_ARGUMENT: return "null argument";
    case CHEETAH_ERR_INVALID_ARGUMENT: return "invalid argument";
    case CHEETAH_ERR_NOT_FINITE: return "non-finite value";
    case CHEETAH_ERR_FILE: return "file error";
    case CHEETAH_ERR_PARSE: return "parse error";
    case CHEETAH_ERR_SOLVER: return "solver failed";
    case CHEETAH_ERR_TIMEOUT: return "timeout";
    case CHEETAH_ERR_NOT_READY: return "not ready";
    case CHEETAH_ERR_BUSY: return "busy";
    case CHEETAH_ERR_INTERNAL: return "internal error";
    case CHEETAH_STATUS_COUNT: break;
  }
  return "unknown status";
}

// Must match VERSION in the Makefile (test/scripts/test_foundation.sh checks it).
CHEETAH_API const char* cheetah_version(void) { return "0.1.0"; }

}  // extern "C"
