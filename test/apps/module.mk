# apps/common and the operator's logic.
TEST_BINS += $(BUILD)/test/test_apps
TEST_APPS_OBJS := $(BUILD)/obj/test/apps/test_common.o $(BUILD)/obj/test/apps/test_operator.o
$(BUILD)/test/test_apps: $(TEST_APPS_OBJS) $(OPERATOR_OBJS) $(APP_COMMON_OBJS) $(LIB_A)
	$(link_cxx) $(LINK_INTERNAL) $(LINK_LCM) $(GTEST_LIBS)

# Loop timing on this machine (make bench): 1 kHz at normal priority and, when permitted, SCHED_FIFO.
$(BUILD)/test/bench_periodic_loop: $(BUILD)/obj/test/apps/bench_periodic_loop.o $(APP_COMMON_OBJS)
	$(link_cxx) -lpthread
BENCH_NAMES += periodic_loop
BENCH_periodic_loop = $(BUILD)/test/bench_periodic_loop
bench: $(BUILD)/test/bench_periodic_loop

# cheetah-ctrl's logic: options, operator link, messages, status, and the closed loop of the controller core
# with the leg-board firmware over in-memory CAN around the simulator.
TEST_BINS += $(BUILD)/test/test_ctrl_app
$(BUILD)/test/test_ctrl_app: $(BUILD)/obj/test/apps/test_ctrl_app.o $(CTRL_OBJS) $(HW_BRIDGE_OBJS) $(APP_COMMON_OBJS) \
                             $(LEGBOARD_A) $(SIM_A) $(LIB_A)
	$(link_cxx) $(LINK_SIM) $(LINK_INTERNAL) $(LINK_LCM) $(GTEST_LIBS) -lm

# Late contact in the closed loop (cheetah-run's experiment loop, truth on every tick).
TEST_BINS += $(BUILD)/test/test_late_contact
$(BUILD)/test/test_late_contact: $(BUILD)/obj/test/apps/test_late_contact.o $(RUN_OBJS) $(HW_BRIDGE_OBJS) \
                                 $(APP_COMMON_OBJS) $(LEGBOARD_A) $(SIM_A) $(LIB_A)
	$(link_cxx) $(LINK_SIM) $(LINK_INTERNAL) $(GTEST_LIBS) -lm
