# The RPC nonlinear program (thesis §3.2-3.4, Appendix B) on IPOPT, and its JSON instance format.
LIB_SRCS += lib/src/rpc/rpc_nlp.cpp lib/src/rpc/ipopt_adapter.cpp lib/src/rpc/rpc_solver.cpp \
            lib/src/rpc/mini_json.cpp lib/src/rpc/rpc_instance_json.cpp
