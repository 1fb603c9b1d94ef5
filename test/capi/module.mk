# C API tests: C++ GoogleTest calling only the C functions, linked to the shared library (rpath to it), so
# the exported symbol set is what is tested.
TEST_BINS += $(BUILD)/test/test_capi
TEST_CAPI_OBJS := $(BUILD)/obj/test/capi/test_model_capi.o $(BUILD)/obj/test/capi/test_estimation_gait_legctl_capi.o \
                  $(BUILD)/obj/test/capi/test_controller_capi.o $(BUILD)/obj/test/capi/test_capi_ranges.o
$(BUILD)/test/test_capi: $(TEST_CAPI_OBJS) $(LIB_SO)
	$(link_cxx) -L$(BUILD)/lib -lcheetahrpc -Wl,-rpath,$(abspath $(BUILD)/lib) $(GTEST_LIBS)
