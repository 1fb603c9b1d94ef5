TEST_BINS += $(BUILD)/test/test_estimation
TEST_ESTIMATION_OBJS := $(BUILD)/obj/test/estimation/test_orientation_kf.o $(BUILD)/obj/test/estimation/test_contact.o
$(BUILD)/test/test_estimation: $(TEST_ESTIMATION_OBJS) $(LIB_A)
	$(link_cxx) $(LINK_INTERNAL) $(GTEST_LIBS)
