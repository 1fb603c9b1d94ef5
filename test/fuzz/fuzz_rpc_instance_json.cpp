// RPC instance files (rpc-bench --write-instances, python -m cheetahrpc solve): rpc::instance_from_json, refusal
// as a false return with a message.  An instance that loads is then given to the NLP as the solver does before
// IPOPT runs (RpcNlp::configure: accepted, or refused with a message).
#include "rpc/rpc_instance_json.h"
#include "rpc/rpc_nlp.h"
#include "test/fuzz/fuzz_util.h"

FUZZ_TARGET {
  cheetah::rpc::RpcInstance inst;
  std::string error;
  bool ok = false;
  cheetah::fuzz::expect_only<std::bad_alloc>("rpc_instance_json", [&] {
    ok = cheetah::rpc::instance_from_json(cheetah::fuzz::as_text(data, size), &inst, &error);
  });
  if (!ok) {
    if (error.empty()) cheetah::fuzz::fail("rpc_instance_json", "refused without a message");
    return 0;
  }
  const cheetah::rpc::RpcProblem& p = inst.problem;
  cheetah::rpc::RpcNlp nlp(p.num_legs, p.num_segments());
  if (!nlp.configure(p, &error) && error.empty())
    cheetah::fuzz::fail("rpc_instance_json", "the NLP refused a loaded instance without a message");
  return 0;
}
