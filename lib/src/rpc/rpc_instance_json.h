// RPC problem instances and solutions as JSON, so that other formulations (scripts/rpc_casadi.py) solve the
// very same problem.  Keys mirror rpc_problem.h; the format is in docs/rpc.md ("Instance files").
#pragma once

#include <string>

#include "rpc/rpc_nlp.h"
#include "rpc/rpc_problem.h"

namespace cheetah::rpc {

struct RpcInstance {
  std::string name;
  RpcProblem problem;
  RpcNlpLimits limits;
};

std::string instance_to_json(const RpcInstance& instance);
// Returns false with a message naming the offending key on malformed input (missing key, wrong size, NaN).
bool instance_from_json(const std::string& text, RpcInstance* out, std::string* error);

std::string solution_to_json(const RpcSolution& solution);
bool solution_from_json(const std::string& text, int num_legs, RpcSolution* out, std::string* error);

bool read_text_file(const std::string& path, std::string* text, std::string* error);
bool write_text_file(const std::string& path, const std::string& text, std::string* error);

}  // namespace cheetah::rpc
