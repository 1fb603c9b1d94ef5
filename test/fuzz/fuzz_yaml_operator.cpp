// Operator limits files (config/operator/limits.yaml): parse_operator_config, refusals as ConfigError.
#include "apps/operator/operator_config.h"
#include "apps/operator/yaml_fields.h"
#include "test/fuzz/fuzz_util.h"

FUZZ_TARGET {
  cheetah::fuzz::expect_only<cheetah::operator_app::ConfigError>("yaml_operator", [&] {
    cheetah::operator_app::parse_operator_config(cheetah::fuzz::as_text(data, size), "fuzz.yaml");
  });
  return 0;
}
