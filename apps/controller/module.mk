# cheetah-ctrl: the locomotion controller as a process (IMU and operator over LCM, legs over CAN).
# The logic (CAN legs, operator link, safety, messages, lockstep RPC scheduling, the node) is in
# libcheetahapps so tests link it; ctrl_main.cpp is only parse, lock, create, run.
CTRL_SRCS := apps/controller/can_legs.cpp apps/controller/operator_link.cpp apps/controller/sim_clock_scheduler.cpp \
             apps/controller/messages.cpp apps/controller/control_core.cpp apps/controller/controller_node.cpp \
             apps/controller/ctrl_options.cpp
APP_SRCS += $(CTRL_SRCS)
CTRL_OBJS := $(patsubst %.cpp,$(BUILD)/obj/%.o,$(CTRL_SRCS))
BINS += $(BUILD)/bin/cheetah-ctrl
$(BUILD)/bin/cheetah-ctrl: $(BUILD)/obj/apps/controller/ctrl_main.o $(CTRL_OBJS) $(HW_BRIDGE_OBJS) $(APP_COMMON_OBJS) \
                           $(LEGBOARD_A) $(LIB_A) $(LCMTYPES_A)
	$(link_cxx) $(LINK_INTERNAL) $(LINK_LCM) -lm
