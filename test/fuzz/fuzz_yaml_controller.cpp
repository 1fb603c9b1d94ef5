// Controller files (config/controller/*.yaml): control::parse_controller_config, refusals as ModelError.
#include "control/controller_config.h"
#include "model/robot_model.h"
#include "test/fuzz/fuzz_util.h"

FUZZ_TARGET {
  cheetah::fuzz::expect_only<cheetah::ModelError>("yaml_controller", [&] {
    cheetah::control::parse_controller_config(cheetah::fuzz::as_text(data, size), "fuzz.yaml");
  });
  return 0;
}
