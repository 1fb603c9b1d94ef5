// Robot files (config/robots/*.yaml): model::parse_robot_model, refusals as ModelError.
#include "model/robot_model.h"
#include "test/fuzz/fuzz_util.h"

FUZZ_TARGET {
  cheetah::fuzz::expect_only<cheetah::ModelError>("yaml_robot", [&] {
    cheetah::parse_robot_model(cheetah::fuzz::as_text(data, size), "fuzz.yaml");
  });
  return 0;
}
