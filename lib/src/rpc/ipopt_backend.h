// The IPOPT NLP solver (rpc_solver.h) as a solver-thread backend.
#pragma once

#include <memory>

#include "rpc/rpc_config.h"
#include "rpc/solver_backend.h"

namespace cheetah::rpc {

// Creates the IPOPT backend for num_legs legs and the config's horizon and solver limits.  Throws
// std::runtime_error when the library was built without the NLP solver.
std::unique_ptr<RpcSolverBackend> make_ipopt_backend(int num_legs, const RpcConfig& config, int print_level = 0);

}  // namespace cheetah::rpc
