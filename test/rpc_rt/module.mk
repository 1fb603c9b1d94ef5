TEST_BINS += $(BUILD)/test/test_rpc_rt $(BUILD)/test/test_rpc_capi
TEST_RPC_RT_OBJS := $(BUILD)/obj/test/rpc_rt/test_segmentation.o $(BUILD)/obj/test/rpc_rt/test_problem_builder.o \
                    $(BUILD)/obj/test/rpc_rt/test_rt_machinery.o $(BUILD)/obj/test/rpc_rt/test_solver_thread.o
$(BUILD)/test/test_rpc_rt: $(TEST_RPC_RT_OBJS) $(LIB_A)
	$(link_cxx) $(LINK_INTERNAL) $(GTEST_LIBS)
# The C API through the shared library, as a C user links it.
$(BUILD)/test/test_rpc_capi: $(BUILD)/obj/test/rpc_rt/test_rpc_capi.o $(LIB_SO)
	$(link_cxx) -L$(BUILD)/lib -lcheetahrpc -Wl,-rpath,$(abspath $(BUILD)/lib) $(GTEST_LIBS)
# A host program with its own IpoptApplications, linking the shared library as a user would: our LDL^T in
# IPOPT's MA27 slot must reach only our own solver (docs/rpc.md, "KKT solver").
TEST_BINS += $(BUILD)/test/test_ipopt_host
$(BUILD)/test/test_ipopt_host: $(BUILD)/obj/test/rpc_rt/test_ipopt_host.o $(LIB_SO)
	$(link_cxx) -L$(BUILD)/lib -lcheetahrpc -Wl,-rpath,$(abspath $(BUILD)/lib) $(call PKG_LIBS,ipopt) $(GTEST_LIBS)
