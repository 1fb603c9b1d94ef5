# Support shared by the processes: stop signals, argument parsing, validated LCM subscriptions, the
# rate-limited logger, the absolute-clock periodic loop and the real-time request.
APP_SRCS += apps/common/stop_signals.cpp apps/common/cli_args.cpp apps/common/rate_limited_log.cpp \
            apps/common/periodic_loop.cpp apps/common/realtime.cpp apps/common/lcm_validate.cpp
