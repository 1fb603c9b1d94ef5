# cheetah-run: in-process closed-loop experiments (controller + simulator + leg boards, simulated latency).
RUN_SRCS := apps/run/run_metrics.cpp apps/run/run_options.cpp apps/run/experiment.cpp apps/run/io_record.cpp
RUN_OBJS := $(patsubst %.cpp,$(BUILD)/obj/%.o,$(RUN_SRCS))
BINS += $(BUILD)/bin/cheetah-run
# ipopt_clocks.cpp replaces IPOPT's getrusage clocks in this program only (see the file), so it is linked here
# and not into RUN_OBJS, which the tests share.
$(BUILD)/bin/cheetah-run: $(BUILD)/obj/apps/run/run_main.o $(BUILD)/obj/apps/run/ipopt_clocks.o $(RUN_OBJS) $(HW_BRIDGE_OBJS) $(APP_COMMON_OBJS) \
                          $(LEGBOARD_A) $(SIM_A) $(LIB_A)
	$(link_cxx) $(LINK_SIM) $(LINK_INTERNAL) -lm
