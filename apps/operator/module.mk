# cheetah-operator: the operator command from a script, the keyboard or a gamepad, on OPERATOR_CMD.
# The logic (config, script, keys, gamepad, message numbering) is in libcheetahapps so tests link it.
OPERATOR_SRCS := apps/operator/operator_command.cpp apps/operator/yaml_fields.cpp apps/operator/operator_config.cpp \
                 apps/operator/command_script.cpp apps/operator/keyboard_input.cpp apps/operator/gamepad_input.cpp \
                 apps/operator/command_message.cpp apps/operator/command_sources.cpp
APP_SRCS += $(OPERATOR_SRCS)
OPERATOR_OBJS := $(patsubst %.cpp,$(BUILD)/obj/%.o,$(OPERATOR_SRCS))
BINS += $(BUILD)/bin/cheetah-operator
$(BUILD)/bin/cheetah-operator: $(BUILD)/obj/apps/operator/operator_main.o $(OPERATOR_OBJS) $(APP_COMMON_OBJS) $(LIB_A)
	$(link_cxx) $(LINK_INTERNAL) $(LINK_LCM)
