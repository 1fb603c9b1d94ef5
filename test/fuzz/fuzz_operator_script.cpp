// Operator scripts (config/operator/demo.yaml, test.yaml): CommandScript::parse, refusals as ConfigError.  A
// script that loads is also played: the command at every entry's time, half-way through its ramp and at the
// end must be finite and a known gait, since the operator publishes it as it is.
#include <cmath>

#include "apps/operator/command_script.h"
#include "apps/operator/yaml_fields.h"
#include "test/fuzz/fuzz_util.h"

namespace {
using cheetah::operator_app::CommandScript;
using cheetah::operator_app::OperatorCommand;

void check(const OperatorCommand& c) {
  if (!std::isfinite(c.vx_mps) || !std::isfinite(c.vy_mps) || !std::isfinite(c.yaw_rate_radps) ||
      !std::isfinite(c.body_height_m))
    cheetah::fuzz::fail("operator_script", "a loaded script commands a non-finite value");
  if (cheetah::operator_app::gait_index(c.gait) < 0)
    cheetah::fuzz::fail("operator_script", "a loaded script commands an unknown gait");
}
}  // namespace

FUZZ_TARGET {
  cheetah::fuzz::expect_only<cheetah::operator_app::ConfigError>("operator_script", [&] {
    const CommandScript s = CommandScript::parse(cheetah::fuzz::as_text(data, size), "fuzz.yaml");
    for (const auto& e : s.entries()) {
      check(s.command_at(e.t_s));
      check(s.command_at(e.t_s + 0.5 * e.ramp_s));
    }
    check(s.command_at(s.duration_s()));
  });
  return 0;
}
