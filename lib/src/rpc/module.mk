# The RPC nonlinear program (thesis §3.2-3.4, Appendix B) on IPOPT, and its JSON instance format.
LIB_SRCS += lib/src/rpc/rpc_nlp.cpp lib/src/rpc/ipopt_adapter.cpp lib/src/rpc/rpc_solver.cpp \
            lib/src/rpc/solve_status.cpp lib/src/rpc/rpc_instance_json.cpp
# IPOPT's KKT solver: a sparse LDL^T (CAMD order) behind the MA27 calling convention.
LIB_SRCS += lib/src/rpc/sparse_ldl.cpp lib/src/rpc/kkt_ma27.cpp
# The real-time machinery (thesis chapter 5): segmentation, problem builder, delay compensation, warm start,
# solver thread.  The loop-side half (solution filter, gait switch, schedulers) is in lib/src/control.
LIB_SRCS += lib/src/rpc/segmentation.cpp lib/src/rpc/rpc_config.cpp lib/src/rpc/problem_builder.cpp \
            lib/src/rpc/delay_compensation.cpp lib/src/rpc/tracking_feedback.cpp lib/src/rpc/rpc_plan.cpp \
            lib/src/rpc/warm_start.cpp lib/src/rpc/solver_thread.cpp \
            lib/src/rpc/ipopt_backend.cpp
# Its C API shim (lib/include/cheetahrpc/rpc.h) is listed here, next to what it wraps.
LIB_SRCS += lib/src/capi/rpc_capi.cpp
