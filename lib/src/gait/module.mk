# Gait table and phase scheduler (thesis 2.25-2.27, Table 6.1).
LIB_SRCS += lib/src/gait/gait_table.cpp
LIB_SRCS += lib/src/gait/gait_scheduler.cpp
# C API (lib/include/cheetahrpc/gait.h).
LIB_SRCS += lib/src/capi/gait_capi.cpp
