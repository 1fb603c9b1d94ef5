# C API shims (extern "C"), one file per module header in lib/include/cheetahrpc/.
LIB_SRCS += lib/src/capi/common_capi.cpp lib/src/capi/model_capi.cpp lib/src/capi/controller_capi.cpp
# Export only cheetah_* from the shared library (see the comment in the map file).
CAPI_EXPORTS_MAP := lib/src/capi/exports.map
$(LIB_SO): LDFLAGS += -Wl,--version-script=$(CAPI_EXPORTS_MAP)
