// Heuristics files (config/heuristics/*.yaml): parse_heuristic_params, refusals as ModelError.
#include "heuristics/heuristic_params.h"
#include "model/robot_model.h"
#include "test/fuzz/fuzz_util.h"

FUZZ_TARGET {
  cheetah::fuzz::expect_only<cheetah::ModelError>("yaml_heuristics", [&] {
    cheetah::parse_heuristic_params(cheetah::fuzz::as_text(data, size), "fuzz.yaml");
  });
  return 0;
}
