# Leg control (thesis 2.20-2.24): swing trajectories, swing/stance torques, joint commands.
LIB_SRCS += lib/src/legctl/swing_trajectory.cpp lib/src/legctl/leg_dynamics.cpp lib/src/legctl/leg_controller.cpp
# C API (lib/include/cheetahrpc/legctl.h).
LIB_SRCS += lib/src/capi/legctl_capi.cpp
