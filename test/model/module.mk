TEST_BINS += $(BUILD)/test/test_model
TEST_MODEL_OBJS := $(BUILD)/obj/test/model/test_kinematics.o $(BUILD)/obj/test/model/test_robot_model.o
$(BUILD)/test/test_model: $(TEST_MODEL_OBJS) $(LIB_A)
	$(link_cxx) $(LINK_INTERNAL) $(GTEST_LIBS)
