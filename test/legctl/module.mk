TEST_BINS += $(BUILD)/test/test_legctl
TEST_LEGCTL_OBJS := $(BUILD)/obj/test/legctl/test_swing_and_torques.o $(BUILD)/obj/test/legctl/test_fixed_base_tracking.o
$(BUILD)/test/test_legctl: $(TEST_LEGCTL_OBJS) $(SIM_A) $(LIB_A)
	$(link_cxx) $(LINK_SIM) $(LINK_INTERNAL) $(GTEST_LIBS)
