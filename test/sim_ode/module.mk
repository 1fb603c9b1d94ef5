# Simulator tests: physics sanity, terrain and materials, joints, disturbances and sensors, collisions of the
# links (ground, each other, the trunk), scenario files.
TEST_BINS += $(BUILD)/test/test_sim_ode
TEST_SIM_ODE_OBJS := $(addprefix $(BUILD)/obj/test/sim_ode/,test_sim_physics.o test_sim_terrain.o \
                     test_sim_dynamics.o test_sim_collisions.o test_scenario.o)
$(BUILD)/test/test_sim_ode: $(TEST_SIM_ODE_OBJS) $(SIM_A) $(LIB_A)
	$(link_cxx) $(LINK_SIM) $(LINK_INTERNAL) $(GTEST_LIBS)
