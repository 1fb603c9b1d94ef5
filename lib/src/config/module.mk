# The one parameter-file reader (strict keys, file:line: key errors) and the data-folder search path.
LIB_SRCS += lib/src/config/config_reader.cpp lib/src/config/data_files.cpp
# The install folder is a fallback of the search path (the program's and library's own location come first).
$(BUILD)/obj/lib/src/config/data_files.o: CPPFLAGS += -DCHEETAH_DATA_DIR='"$(PREFIX)/share/cheetahrpc/config"'
