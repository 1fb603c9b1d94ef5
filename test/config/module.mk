# The one config reader and the data-file search path (test/config/test_config.cpp): every file kind, so the
# operator's and the simulator's loaders are linked too.
TEST_BINS += $(BUILD)/test/test_config
TEST_CONFIG_OBJS := $(BUILD)/obj/test/config/test_config.o
$(BUILD)/test/test_config: $(TEST_CONFIG_OBJS) $(OPERATOR_OBJS) $(APP_COMMON_OBJS) $(SIM_A) $(LIB_A)
	$(link_cxx) $(LINK_SIM) $(LINK_INTERNAL) $(LINK_LCM) $(GTEST_LIBS)
