/* cheetah-rpc C API, the umbrella header: include this one.  C99.
 * Conventions (docs/api.md): every call returns a cheetah_status; opaque handles are created with
 * cheetah_<thing>_create / _load (..., &out) and freed with cheetah_<thing>_destroy (NULL is a no-op);
 * cheetah_<thing>_last_error(handle) gives the message of the last failed call on that handle.
 * Units SI; legs FR, FL, BR, BL; joints abad, hip, knee. */
#ifndef CHEETAHRPC_H
#define CHEETAHRPC_H

#include "cheetahrpc/common.h"
#include "cheetahrpc/model.h"
#include "cheetahrpc/estimation.h"
#include "cheetahrpc/gait.h"
#include "cheetahrpc/legctl.h"
#include "cheetahrpc/rpc.h"
#include "cheetahrpc/controller.h"

#endif /* CHEETAHRPC_H */
