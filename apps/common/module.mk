# Support shared by the processes: stop signals, argument parsing, validated LCM subscriptions, the
# rate-limited logger, the absolute-clock periodic loop, its lateness histogram and the real-time request.
APP_COMMON_SRCS := apps/common/stop_signals.cpp apps/common/cli_args.cpp apps/common/rate_limited_log.cpp \
                   apps/common/periodic_loop.cpp apps/common/realtime.cpp apps/common/lcm_validate.cpp \
                   apps/common/instance_lock.cpp apps/common/lateness_histogram.cpp
APP_SRCS += $(APP_COMMON_SRCS)
# Objects by name, for programs that want only these (and not all of libcheetahapps).
APP_COMMON_OBJS := $(patsubst %.cpp,$(BUILD)/obj/%.o,$(APP_COMMON_SRCS))
