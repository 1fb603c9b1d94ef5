# Robot model: parameter files and per-leg kinematics.
LIB_SRCS += lib/src/model/robot_model.cpp lib/src/model/kinematics.cpp
