// RPC files (config/rpc/*.yaml): rpc::parse_rpc_config, refusals as ModelError.
#include "model/robot_model.h"
#include "rpc/rpc_config.h"
#include "test/fuzz/fuzz_util.h"

FUZZ_TARGET {
  cheetah::fuzz::expect_only<cheetah::ModelError>("yaml_rpc", [&] {
    cheetah::rpc::parse_rpc_config(cheetah::fuzz::as_text(data, size), "fuzz.yaml");
  });
  return 0;
}
