# ODE physics: the simulator library (libcheetahsim.a) and the cheetah-sim process.
SIM_SRCS += sim_ode/scenario.cpp sim_ode/simulator.cpp sim_ode/joint_pd.cpp
