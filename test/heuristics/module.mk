TEST_BINS += $(BUILD)/test/test_heuristics
TEST_HEURISTICS_OBJS := $(BUILD)/obj/test/heuristics/test_heuristics.o \
                        $(BUILD)/obj/test/heuristics/test_heuristic_switches.o
$(BUILD)/test/test_heuristics: $(TEST_HEURISTICS_OBJS) $(LIB_A)
	$(link_cxx) $(LINK_INTERNAL) $(GTEST_LIBS)
