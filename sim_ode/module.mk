# ODE physics: the simulator library (libcheetahsim.a) and the cheetah-sim process.
SIM_SRCS += sim_ode/scenario.cpp sim_ode/simulator.cpp sim_ode/joint_pd.cpp sim_ode/stand_test.cpp \
            sim_ode/sim_process.cpp
BINS += $(BUILD)/bin/cheetah-sim
$(BUILD)/obj/sim_ode/cheetah_sim_main.o: | $(LCM_STAMP)
$(BUILD)/obj/sim_ode/cheetah_sim_main.o: CXXFLAGS += $(call PKG_CFLAGS,$(PKGS_CORE) $(PKGS_SIM) $(PKGS_LCM))
$(BUILD)/bin/cheetah-sim: $(BUILD)/obj/sim_ode/cheetah_sim_main.o $(BUILD)/obj/apps/common/cli_args.o \
                          $(BUILD)/obj/apps/common/lcm_validate.o $(BUILD)/obj/apps/common/rate_limited_log.o \
                          $(BUILD)/obj/apps/common/lateness_histogram.o $(SIM_A) $(LIB_A)
	$(link_cxx) $(LINK_SIM) $(LINK_INTERNAL) $(LINK_LCM)
BENCH_NAMES += sim_solver
BENCH_sim_solver = $(BUILD)/bin/cheetah-sim --bench
-include $(BUILD)/obj/sim_ode/cheetah_sim_main.d
# LCM's C++ coretypes decode doubles through an int64_t* cast: under -O2's strict aliasing a value-initialised
# message (`motor_torque_t m{}`) decodes every double as 0 (measured with lcm 1.4 and GCC 12).  The process
# decodes torques and pushes, so it is compiled without that assumption.
$(BUILD)/obj/sim_ode/sim_process.o: CXXFLAGS += -fno-strict-aliasing
