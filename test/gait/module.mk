TEST_BINS += $(BUILD)/test/test_gait
TEST_GAIT_OBJS := $(BUILD)/obj/test/gait/test_gait_scheduler.o
$(BUILD)/test/test_gait: $(TEST_GAIT_OBJS) $(LIB_A)
	$(link_cxx) $(LINK_INTERNAL) $(GTEST_LIBS)
