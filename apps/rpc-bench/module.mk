# rpc-bench: the RPC NLP's deterministic instances, timing, and JSON instance files.
BINS += $(BUILD)/bin/rpc-bench
RPC_BENCH_OBJS := $(BUILD)/obj/apps/rpc-bench/main.o $(BUILD)/obj/apps/rpc-bench/bench_runner.o \
                  $(BUILD)/obj/apps/rpc-bench/bench_instances.o $(BUILD)/obj/apps/rpc-bench/closed_loop.o \
                  $(BUILD)/obj/apps/rpc-bench/bench_clock.o
$(BUILD)/bin/rpc-bench: $(RPC_BENCH_OBJS) $(BUILD)/obj/apps/common/cli_args.o $(LIB_A)
	$(link_cxx) $(LINK_INTERNAL)
# Our solve times next to the CasADi formulation's, on the same instances, in one run (exit 1 if they disagree).
BENCH_NAMES += rpc_casadi
BENCH_rpc_casadi = python3 scripts/rpc_casadi.py --compare --bench-bin $(BUILD)/bin/rpc-bench
# Closed-loop solve sequences through the solver thread's pipeline (schedule moving, warm starts).
BENCH_NAMES += rpc_closed_loop
BENCH_rpc_closed_loop = $(BUILD)/bin/rpc-bench --closed-loop
# IPOPT's two KKT solvers (our LDL^T, MUMPS) on the same instances and sequences, one after the other: ratios.
BENCH_NAMES += rpc_kkt rpc_kkt_closed_loop
BENCH_rpc_kkt = $(BUILD)/bin/rpc-bench --compare-linear-solvers --repeats 20
BENCH_rpc_kkt_closed_loop = $(BUILD)/bin/rpc-bench --closed-loop --compare-linear-solvers
