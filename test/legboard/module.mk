# Leg-board firmware, CAN transports and the host side.
TEST_BINS += $(BUILD)/test/test_legboard $(BUILD)/test/test_hw_bridge
TEST_LEGBOARD_OBJS := $(BUILD)/obj/test/legboard/test_mc_protocol.o $(BUILD)/obj/test/legboard/test_legboard.o \
                      $(BUILD)/obj/test/legboard/test_can_transport.o
$(BUILD)/test/test_legboard: $(TEST_LEGBOARD_OBJS) $(LEGBOARD_A)
	$(link_cxx) -lm $(GTEST_LIBS)
$(BUILD)/test/test_hw_bridge: $(BUILD)/obj/test/legboard/test_hw_bridge.o $(BUILD)/obj/test/legboard/test_actuator_config.o \
                              $(HW_BRIDGE_OBJS) $(LEGBOARD_A) $(LIB_A)
	$(link_cxx) $(LINK_INTERNAL) -lm $(GTEST_LIBS)

# Frames per second through the in-memory and the UDP fallback bus, and the actuator path against the ideal
# actuators, side by side (make bench).
$(BUILD)/test/bench_can_transport: $(BUILD)/obj/test/legboard/bench_can_transport.o $(HW_BRIDGE_OBJS) $(LEGBOARD_A) $(LIB_A)
	$(link_cxx) $(LINK_INTERNAL) -lm
BENCH_NAMES += can_transport
BENCH_can_transport = $(BUILD)/test/bench_can_transport
bench: $(BUILD)/test/bench_can_transport
