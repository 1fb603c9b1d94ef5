TEST_BINS += $(BUILD)/test/test_control
TEST_CONTROL_OBJS := $(BUILD)/obj/test/control/test_plan_tracking.o $(BUILD)/obj/test/control/test_safety_core.o \
    $(BUILD)/obj/test/control/test_contact_stage.o $(BUILD)/obj/test/control/test_plan_executor.o \
    $(BUILD)/obj/test/control/test_leg_references.o $(BUILD)/obj/test/control/test_locomotion_controller.o \
    $(BUILD)/obj/test/control/test_heuristic_adaptation.o
$(BUILD)/test/test_control: $(TEST_CONTROL_OBJS) $(LIB_A)
	$(link_cxx) $(LINK_INTERNAL) $(GTEST_LIBS)
