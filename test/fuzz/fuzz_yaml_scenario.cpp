// Scenario files (config/scenarios/*.yaml): sim::parse_scenario, refusals as ScenarioError.
#include "sim_ode/scenario.h"
#include "test/fuzz/fuzz_util.h"

FUZZ_TARGET {
  cheetah::fuzz::expect_only<cheetah::sim::ScenarioError>("yaml_scenario", [&] {
    cheetah::sim::parse_scenario(cheetah::fuzz::as_text(data, size), "fuzz.yaml");
  });
  return 0;
}
