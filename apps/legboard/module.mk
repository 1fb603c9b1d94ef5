# cheetah-legboard: the leg-board process (boards on CAN, simulator link over LCM).
BINS += $(BUILD)/bin/cheetah-legboard
LEGBOARD_APP_OBJS := $(BUILD)/obj/apps/legboard/main.o $(BUILD)/obj/apps/legboard/legboard_node.o
$(BUILD)/bin/cheetah-legboard: $(LEGBOARD_APP_OBJS) $(HW_BRIDGE_OBJS) $(APP_COMMON_OBJS) $(LEGBOARD_A) $(LIB_A) $(LCMTYPES_A)
	$(link_cxx) $(LINK_INTERNAL) $(LINK_LCM) -lm
