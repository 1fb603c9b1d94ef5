// C++ -> C conversions shared by the module shims and the controller's (which reports the same estimate and
// plan types).
#pragma once

#include "cheetahrpc/estimation.h"
#include "cheetahrpc/rpc.h"
#include "estimation/state_estimator.h"
#include "rpc/rpc_plan.h"

namespace cheetah::capi {

void estimate_to_c(const StateEstimate& s, cheetah_estimate* out);
void plan_to_c(const rpc::RpcPlan& p, cheetah_rpc_plan* out);

}  // namespace cheetah::capi
