# Examples of the C API, built as strict C99 against the shared library.  The rpath $ORIGIN/../lib finds the
# library both in the build tree (build/bin -> build/lib) and after `make install` (PREFIX/bin -> PREFIX/lib).
EXAMPLE_CFLAGS := -std=c99 -Wall -Wextra -Werror -pedantic
BINS += $(BUILD)/bin/print_feet
$(BUILD)/obj/apps/examples/%.o: apps/examples/%.c
	@mkdir -p $(@D)
	gcc $(EXAMPLE_CFLAGS) $(OPT) -Ilib/include -MMD -MP -c $< -o $@
$(BUILD)/bin/print_feet: $(BUILD)/obj/apps/examples/print_feet.o $(LIB_SO)
	@mkdir -p $(@D)
	gcc -o $@ $< -L$(BUILD)/lib -lcheetahrpc -Wl,-rpath,'$$ORIGIN/../lib' $(LDFLAGS)
