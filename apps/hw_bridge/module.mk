# Host side of the CAN path: per-leg driver, actuator parameters from the robot file, the in-process
# actuator path, and cheetah-can-check.
HW_BRIDGE_SRCS := apps/hw_bridge/leg_can_driver.cpp apps/hw_bridge/actuator_config.cpp \
                  apps/hw_bridge/actuator_path.cpp apps/hw_bridge/can_check.cpp
APP_SRCS += $(HW_BRIDGE_SRCS)
# Objects by name, for programs that want only these (and not all of libcheetahapps).
HW_BRIDGE_OBJS := $(patsubst %.cpp,$(BUILD)/obj/%.o,$(HW_BRIDGE_SRCS))
BINS += $(BUILD)/bin/cheetah-can-check
$(BUILD)/bin/cheetah-can-check: $(BUILD)/obj/apps/hw_bridge/can_check_main.o $(HW_BRIDGE_OBJS) $(APP_COMMON_OBJS) \
                                $(LEGBOARD_A) $(LIB_A)
	$(link_cxx) $(LINK_INTERNAL) -lm
# cheetah-can-frame: one frame packed/unpacked by the protocol code (needs only liblegboard).
BINS += $(BUILD)/bin/cheetah-can-frame
$(BUILD)/bin/cheetah-can-frame: $(BUILD)/obj/apps/hw_bridge/can_frame_main.o $(LEGBOARD_A)
	$(link_cxx) -lm
