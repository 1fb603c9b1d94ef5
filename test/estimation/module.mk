# Estimation tests: synthetic ground truth (test_orientation_kf, test_contact) and the ODE simulator's
# (test_estimation_sim).
TEST_BINS += $(BUILD)/test/test_estimation
TEST_ESTIMATION_OBJS := $(BUILD)/obj/test/estimation/test_orientation_kf.o $(BUILD)/obj/test/estimation/test_contact.o \
                        $(BUILD)/obj/test/estimation/test_estimation_sim.o
$(BUILD)/test/test_estimation: $(TEST_ESTIMATION_OBJS) $(SIM_A) $(LIB_A)
	$(link_cxx) $(LINK_SIM) $(LINK_INTERNAL) $(GTEST_LIBS)
