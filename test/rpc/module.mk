# Tests of the RPC NLP, its IPOPT adapter and its instance files.
TEST_BINS += $(BUILD)/test/test_rpc_nlp
TEST_RPC_NLP_OBJS := $(BUILD)/obj/test/rpc/test_rpc_nlp.o $(BUILD)/obj/apps/rpc-bench/bench_instances.o
$(BUILD)/test/test_rpc_nlp: $(TEST_RPC_NLP_OBJS) $(LIB_A)
	$(link_cxx) $(LINK_INTERNAL) $(GTEST_LIBS)
# IPOPT's KKT solver (sparse LDL^T behind the MA27 interface) against dense Eigen, and against MUMPS in IPOPT.
TEST_BINS += $(BUILD)/test/test_sparse_ldl
$(BUILD)/test/test_sparse_ldl: $(BUILD)/obj/test/rpc/test_sparse_ldl.o $(BUILD)/obj/apps/rpc-bench/bench_instances.o $(LIB_A)
	$(link_cxx) $(LINK_INTERNAL) $(GTEST_LIBS)
