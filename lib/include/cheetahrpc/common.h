/* cheetah-rpc C API: common definitions (status codes, export macro, version).
 * C99; every function of the API returns a cheetah_status.  Units SI.  Legs FR, FL, BR, BL (thesis order),
 * joints abad, hip, knee; leg arrays are indexed 3*leg + joint or 3*leg + axis. */
#ifndef CHEETAHRPC_COMMON_H
#define CHEETAHRPC_COMMON_H

#include <stddef.h>
#include <stdint.h>

#if defined(CHEETAH_BUILDING_LIB)
#define CHEETAH_API __attribute__((visibility("default")))
#else
#define CHEETAH_API
#endif

#ifdef __cplusplus
extern "C" {
#endif

typedef enum cheetah_status {
  CHEETAH_OK = 0,
  CHEETAH_ERR_NULL_ARGUMENT,    /* a required pointer was NULL */
  CHEETAH_ERR_INVALID_ARGUMENT, /* a value is out of its range or inconsistent */
  CHEETAH_ERR_NOT_FINITE,       /* a NaN or infinite input was refused */
  CHEETAH_ERR_FILE,             /* a file could not be opened or read */
  CHEETAH_ERR_PARSE,            /* a file or text is malformed (message names the key) */
  CHEETAH_ERR_SOLVER,           /* the optimizer did not succeed */
  CHEETAH_ERR_TIMEOUT,          /* a time limit passed */
  CHEETAH_ERR_NOT_READY,        /* nothing available yet (e.g. no solution so far) */
  CHEETAH_ERR_BUSY,             /* the resource is in use */
  CHEETAH_ERR_INTERNAL,         /* an unexpected internal error (a bug) */
  CHEETAH_STATUS_COUNT
} cheetah_status;

/* A static, human-readable name of a status; never NULL. */
CHEETAH_API const char* cheetah_status_string(cheetah_status status);

/* Library version as "MAJOR.MINOR.PATCH"; never NULL. */
CHEETAH_API const char* cheetah_version(void);

#define CHEETAH_NUM_LEGS_MAX 8

#ifdef __cplusplus
}
#endif

#endif /* CHEETAHRPC_COMMON_H */
