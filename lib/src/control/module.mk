# The locomotion controller (thesis Fig. 2-5 / 3-1) assembled from estimation, gait, RPC and leg control.
LIB_SRCS += lib/src/control/controller_config.cpp lib/src/control/rpc_scheduler.cpp \
            lib/src/control/locomotion_controller.cpp lib/src/control/plan_tracking.cpp \
            lib/src/control/solution_filter.cpp lib/src/control/gait_switch_policy.cpp \
            lib/src/control/contact_stage.cpp lib/src/control/plan_executor.cpp lib/src/control/leg_references.cpp \
            lib/src/control/safety_core.cpp lib/src/control/heuristic_adaptation.cpp
