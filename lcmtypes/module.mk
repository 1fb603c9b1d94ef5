# LCM message types: C, C++, Python and a Java jar are generated into build/lcmtypes.
LCM_GEN     ?= /usr/bin/lcm-gen
LCM_JAR     ?= /usr/share/java/lcm.jar
LCMTYPES    := $(sort $(wildcard lcmtypes/*.lcm))
LCM_STAMP   := $(BUILD)/lcmtypes/.stamp
LCM_C_SRCS   = $(patsubst lcmtypes/%.lcm,$(BUILD)/lcmtypes/c/cheetah_%.c,$(LCMTYPES))
LCM_C_OBJS   = $(patsubst %.c,%.o,$(LCM_C_SRCS))
LCMTYPES_A  := $(BUILD)/lib/libcheetahlcm.a
LCMTYPES_JAR := $(BUILD)/lcmtypes/cheetah_lcmtypes.jar

$(LCM_STAMP): $(LCMTYPES)
	@mkdir -p $(BUILD)/lcmtypes/c $(BUILD)/lcmtypes/cpp $(BUILD)/lcmtypes/python $(BUILD)/lcmtypes/java
	$(LCM_GEN) --lazy -c --c-cpath $(BUILD)/lcmtypes/c --c-hpath $(BUILD)/lcmtypes/c $(LCMTYPES)
	$(LCM_GEN) --lazy -x --cpp-hpath $(BUILD)/lcmtypes/cpp $(LCMTYPES)
	$(LCM_GEN) --lazy -p --ppath $(BUILD)/lcmtypes/python $(LCMTYPES)
	$(LCM_GEN) --lazy -j --jpath $(BUILD)/lcmtypes/java $(LCMTYPES)
	@touch $@

# The C sources include "cheetah_x.h" (C headers live beside them); their objects need the stamp first.
$(BUILD)/lcmtypes/c/%.o: $(LCM_STAMP)
	$(CC) -std=c99 $(OPT) -fPIC -I$(BUILD)/lcmtypes/c $(call PKG_CFLAGS,lcm) -c $(BUILD)/lcmtypes/c/$*.c -o $@

$(LCMTYPES_A): $(LCM_STAMP) $(LCM_C_OBJS)
	@mkdir -p $(@D); rm -f $@; ar rcs $@ $(LCM_C_OBJS)

$(LCMTYPES_JAR): $(LCM_STAMP)
	@rm -rf $(BUILD)/lcmtypes/classes; mkdir -p $(BUILD)/lcmtypes/classes
	javac -nowarn -cp $(LCM_JAR) -d $(BUILD)/lcmtypes/classes $$(find $(BUILD)/lcmtypes/java -name '*.java')
	jar cf $@ -C $(BUILD)/lcmtypes/classes .

## lcmtypes: generate the LCM message types (C, C++, Java jar, Python) and build their library
lcmtypes: $(LCM_STAMP) $(LCMTYPES_A) $(LCMTYPES_JAR)

# Everything that includes generated headers waits for them.
LCM_HEADERS_READY := $(LCM_STAMP)
