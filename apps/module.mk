# Each app folder owns a fragment that appends to BINS (and APP_SRCS for shared app support code).
APP_MODULES := examples common hw_bridge controller operator run rpc-bench legboard sim
-include $(addprefix apps/,$(addsuffix /module.mk,$(APP_MODULES)))
