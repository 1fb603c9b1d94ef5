# Simulator tests: physics sanity, scenario files.
TEST_BINS += $(BUILD)/test/test_sim_ode
TEST_SIM_ODE_OBJS := $(BUILD)/obj/test/sim_ode/test_sim_physics.o $(BUILD)/obj/test/sim_ode/test_scenario.o
$(BUILD)/test/test_sim_ode: $(TEST_SIM_ODE_OBJS) $(SIM_A) $(LIB_A)
	$(link_cxx) $(LINK_SIM) $(LINK_INTERNAL) $(GTEST_LIBS)
