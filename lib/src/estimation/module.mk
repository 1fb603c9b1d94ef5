# State estimation (thesis 2.11-2.19), contact estimation (2.28-2.38), event-based gait FSM (Fig. 2-9).
LIB_SRCS += lib/src/estimation/orientation_filter.cpp lib/src/estimation/position_velocity_kf.cpp \
            lib/src/estimation/contact_estimator.cpp lib/src/estimation/gait_event_fsm.cpp \
            lib/src/estimation/state_estimator.cpp lib/src/estimation/leg_force_observer.cpp \
            lib/src/estimation/estimator_config.cpp
# C API (lib/include/cheetahrpc/estimation.h).
LIB_SRCS += lib/src/capi/estimation_capi.cpp
