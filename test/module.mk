# Tests mirror the source tree; each subfolder owns a fragment that appends to TEST_BINS.
TEST_MODULES := config model estimation gait legctl heuristics rpc rpc_rt control capi sim_ode legboard apps
-include $(addprefix test/,$(addsuffix /module.mk,$(TEST_MODULES)))
# The fuzz targets (built only by `make fuzz`, with clang).
-include test/fuzz/module.mk
