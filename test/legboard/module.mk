# Leg-board firmware, CAN transports and the host side.
TEST_BINS += $(BUILD)/test/test_legboard $(BUILD)/test/test_hw_bridge
TEST_LEGBOARD_OBJS := $(BUILD)/obj/test/legboard/test_mc_protocol.o $(BUILD)/obj/test/legboard/test_legboard.o \
                      $(BUILD)/obj/test/legboard/test_can_transport.o
$(BUILD)/test/test_legboard: $(TEST_LEGBOARD_OBJS) $(LEGBOARD_A)
	$(link_cxx) -lm $(GTEST_LIBS)
$(BUILD)/test/test_hw_bridge: $(BUILD)/obj/test/legboard/test_hw_bridge.o $(HW_BRIDGE_OBJS) $(LEGBOARD_A) $(LIB_A)
	$(link_cxx) $(LINK_INTERNAL) -lm $(GTEST_LIBS)
