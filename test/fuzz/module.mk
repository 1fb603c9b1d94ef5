# libFuzzer targets (docs/reliability.md, "Fuzzing").  Built only by `make fuzz` / `make fuzz-build`, which run a
# make of their own with clang, -fsanitize=fuzzer-no-link,address,undefined on every object, into $(FUZZ_BUILD)
# (build-fuzz/ by default); never part of `all`.  Each target is one test/fuzz/fuzz_<name>.cpp.
FUZZ_NAMES := lcm_ctrl lcm_operator lcm_legboard lcm_sim can_legboard can_host \
              yaml_robot yaml_controller yaml_heuristics yaml_rpc yaml_scenario yaml_operator \
              operator_script rpc_instance_json
FUZZ_BINS := $(addprefix $(BUILD)/fuzz/fuzz_,$(FUZZ_NAMES))
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 60
FUZZ_SANITIZE := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
# What the targets link, object by object: only the code under test and what it calls (the loaders, the NLP's
# configure, the validators, the CAN code), not the whole library, so that the instrumented build stays a few
# CPU-minutes.  A target that starts to need another object fails to link and names the symbol: add it here.
FUZZ_OBJS := $(addprefix $(BUILD)/obj/, \
  lib/src/config/config_reader.o lib/src/model/robot_model.o lib/src/control/controller_config.o \
  lib/src/control/heuristic_adaptation.o lib/src/estimation/estimator_config.o lib/src/gait/gait_table.o \
  lib/src/heuristics/heuristic_params.o lib/src/heuristics/heuristics.o lib/src/rpc/rpc_config.o \
  lib/src/rpc/rpc_instance_json.o lib/src/rpc/rpc_nlp.o lib/src/rpc/solve_status.o sim_ode/scenario.o \
  apps/common/lcm_validate.o apps/common/rate_limited_log.o apps/controller/operator_link.o \
  apps/hw_bridge/leg_can_driver.o apps/operator/command_script.o apps/operator/operator_command.o \
  apps/operator/operator_config.o apps/operator/yaml_fields.o)

$(BUILD)/obj/test/fuzz/%.o: CXXFLAGS += $(call PKG_CFLAGS,$(PKGS_CORE) $(PKGS_SIM) $(PKGS_LCM))
$(BUILD)/fuzz/fuzz_%: $(BUILD)/obj/test/fuzz/fuzz_%.o $(FUZZ_OBJS) $(LEGBOARD_A)
	@mkdir -p $(@D)
	$(CXX) -fsanitize=fuzzer $(FUZZ_SANITIZE) -o $@ $(filter %.o %.a,$^) $(call PKG_LIBS,yaml-cpp) $(LINK_LCM) -lm

# The targets themselves (run inside the make of `fuzz-build`, with BUILD=$(FUZZ_BUILD)).
## fuzz-targets: the fuzz targets' link step alone, inside fuzz-build's make (BUILD=build-fuzz); use fuzz-build
fuzz-targets: $(FUZZ_BINS)

FUZZ_MAKE = $(MAKE) --no-print-directory BUILD=$(FUZZ_BUILD) CC=clang CXX=clang++ OPT="-O1 -g" \
            EXTRA_CFLAGS="-fsanitize=fuzzer-no-link $(FUZZ_SANITIZE)" \
            EXTRA_CXXFLAGS="-fsanitize=fuzzer-no-link $(FUZZ_SANITIZE)" \
            EXTRA_LDFLAGS="$(FUZZ_SANITIZE)"
## fuzz-build: build the libFuzzer targets with clang and ASan/UBSan into build-fuzz/ (FUZZ_BUILD)
fuzz-build:
	@$(FUZZ_MAKE) fuzz-targets
## fuzz: build, then run every fuzz target FUZZ_SECONDS (60) each; fails on a crash, leak or timeout
fuzz: fuzz-build
	@python3 scripts/fuzz.py --build $(FUZZ_BUILD) --seconds $(FUZZ_SECONDS)

.PHONY: fuzz fuzz-build fuzz-targets
-include $(wildcard $(BUILD)/obj/test/fuzz/*.d)
