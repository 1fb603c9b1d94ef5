# Locomotion heuristics (thesis Appendix C) and, until lib/src/rpc has its own fragment, the RPC real-time
# machinery (lib/src/rpc/rpc_rt.mk lists the same files).
LIB_SRCS += lib/src/heuristics/heuristics.cpp lib/src/heuristics/heuristic_params.cpp
LIB_SRCS += lib/src/rpc/segmentation.cpp lib/src/rpc/rpc_config.cpp lib/src/rpc/problem_builder.cpp
LIB_SRCS += lib/src/rpc/delay_compensation.cpp lib/src/rpc/gait_switch_policy.cpp lib/src/rpc/rpc_plan.cpp \
            lib/src/rpc/solution_filter.cpp
LIB_SRCS += lib/src/rpc/warm_start.cpp lib/src/rpc/solver_thread.cpp lib/src/rpc/ipopt_backend.cpp
