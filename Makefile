# cheetah-rpc: the one build entry.  `make help` lists the targets.
#
# Each folder owns a `module.mk` fragment with its explicit source list; this file
# holds the shared rules.  Fragments append to:
#   LIB_SRCS     C++ sources of libcheetahrpc (compiled -fPIC, hidden visibility)
#   SIM_SRCS     C++ sources of the ODE simulator library (build/lib/libcheetahsim.a)
#   LEGBOARD_SRCS C sources of the leg-board firmware library (build/lib/liblegboard.a)
#   APP_SRCS     C/C++ sources of the apps' shared support (build/lib/libcheetahapps.a)
#   BINS         programs to build into build/bin
#   TEST_BINS    test programs (GoogleTest) run by `make test`
#   BENCH_NAMES  names of the benchmarks run by `make bench`; BENCH_<name> is each one's shell command
#                (a name list, not a list of commands: make splits a list on spaces, arguments included)
SHELL := /bin/bash
.DEFAULT_GOAL := all
.SUFFIXES:
# Build in parallel on every core by default (the two README commands are plain `make demo` / `make test`);
# JOBS=1 for a serial build.
JOBS    ?= $(shell nproc 2>/dev/null || echo 2)
MAKEFLAGS += -j$(JOBS)

# Set-up comes before everything else: scripts/setup.sh installs the Debian and Python packages when any is
# missing (a 0.3 s check otherwise).  It runs here, while the Makefile is read, and not as a prerequisite: with
# -j a prerequisite runs beside the other rules, and on a fresh machine lcm-gen and the compiler then started
# before they were installed.  `make clean` / `make help` skip it; sub-makes inherit it.
ifneq ($(filter-out clean help,$(or $(MAKECMDGOALS),all)),)
ifeq ($(MAKELEVEL),0)
$(shell bash scripts/setup.sh --quiet >&2)
ifneq ($(.SHELLSTATUS),0)
$(error scripts/setup.sh failed (its message is above); nothing was built)
endif
endif
endif

BUILD   ?= build
PREFIX  ?= /usr/local
DESTDIR ?=
VERSION := 0.1.0
SOVER   := 0

PKGS_CORE := eigen3 ipopt yaml-cpp
PKGS_SIM  := ode
PKGS_LCM  := lcm
# SuiteSparse (CAMD, for the KKT solver's order) has no pkg-config file in Debian 12.
SUITESPARSE_LIBS := -lcamd
# The installed library's private link needs (cheetahrpc.pc Libs.private); the C header needs no other package's
# headers, so the .pc file names no Requires (their Cflags would leak Eigen's and IPOPT's include paths).
PC_LIBS_PRIVATE := -lipopt -lyaml-cpp $(SUITESPARSE_LIBS) -lpthread
PKG_CFLAGS = $(shell pkg-config --cflags $(1) 2>/dev/null)
PKG_LIBS   = $(shell pkg-config --libs $(1) 2>/dev/null)

CXX      ?= g++
CC       ?= gcc
OPT      ?= -O2 -g
WARN     := -Wall -Wextra
CPPFLAGS := -MMD -MP -Ilib/include -Ilib/src -I. -I$(BUILD)/lcmtypes/cpp -I$(BUILD)/lcmtypes/c
# -fno-strict-aliasing: LCM's generated C++ decoders type-pun doubles; GCC 12 at -O2 decoded a value-initialised
# message's doubles as 0 without it (see docs/sim.md).
CXXFLAGS := -std=c++17 $(OPT) $(WARN) -fPIC -fno-strict-aliasing $(EXTRA_CXXFLAGS)
CFLAGS   := -std=c99 $(OPT) $(WARN) -fPIC $(EXTRA_CFLAGS)
LDFLAGS  := $(EXTRA_LDFLAGS)

LIB_SRCS :=
SIM_SRCS :=
LEGBOARD_SRCS :=
APP_SRCS :=
BINS :=
TEST_BINS :=
BENCH_NAMES :=

# Link helpers used by fragments.  Internal C++ users link the static archive
# (hidden symbols are reachable there); C API users link the shared library.
LINK_INTERNAL = $(LIB_A) $(call PKG_LIBS,$(PKGS_CORE)) $(SUITESPARSE_LIBS) -lpthread
LINK_SIM      = $(SIM_A) $(call PKG_LIBS,$(PKGS_SIM))
LINK_LCM      = $(call PKG_LIBS,$(PKGS_LCM))
GTEST_LIBS    = $(call PKG_LIBS,gtest_main) -lpthread
# Recipe for a C++ program: objects and archives first, then the libraries.
# Use as:  $(BUILD)/bin/foo: objs... archives... ; $(link_cxx) EXTRA_LIBS
define link_cxx
	@mkdir -p $(@D)
	$(CXX) -o $@ $(filter %.o %.a,$^) $(LDFLAGS)
endef

# Archive names come before the fragments, which use them as prerequisites.
LIB_SO      := $(BUILD)/lib/libcheetahrpc.so.$(VERSION)
LIB_SONAME  := libcheetahrpc.so.$(SOVER)
LIB_A       := $(BUILD)/lib/libcheetahrpc_internal.a
SIM_A       := $(BUILD)/lib/libcheetahsim.a
LEGBOARD_A  := $(BUILD)/lib/liblegboard.a
APP_A       := $(BUILD)/lib/libcheetahapps.a

# The fragments, in dependency order.  A fragment that does not exist yet is skipped.
MODULES := lcmtypes lib/src/config lib/src/model lib/src/estimation lib/src/gait lib/src/legctl \
           lib/src/heuristics lib/src/rpc lib/src/control lib/src/capi \
           sim_ode legboard apps test
-include $(addsuffix /module.mk,$(MODULES))

LIB_OBJS      := $(patsubst %.cpp,$(BUILD)/obj/%.o,$(LIB_SRCS))
SIM_OBJS      := $(patsubst %.cpp,$(BUILD)/obj/%.o,$(SIM_SRCS))
LEGBOARD_OBJS := $(patsubst %.c,$(BUILD)/obj/%.o,$(LEGBOARD_SRCS))
APP_OBJS      := $(patsubst %.c,$(BUILD)/obj/%.o,$(patsubst %.cpp,$(BUILD)/obj/%.o,$(APP_SRCS)))


# Generated LCM headers come before anything that may include them.
$(SIM_OBJS) $(APP_OBJS) $(LEGBOARD_OBJS): | $(LCM_STAMP)
$(BUILD)/obj/test/%.o: | $(LCM_STAMP)

# Library objects: hidden visibility, only CHEETAH_API symbols exported.
$(BUILD)/obj/lib/%.o: CXXFLAGS += -fvisibility=hidden -fvisibility-inlines-hidden -DCHEETAH_BUILDING_LIB $(call PKG_CFLAGS,$(PKGS_CORE))
$(SIM_OBJS): CXXFLAGS += $(call PKG_CFLAGS,$(PKGS_CORE) $(PKGS_SIM))
# Tests and apps see every dependency's headers.
$(BUILD)/obj/test/%.o: CXXFLAGS += $(call PKG_CFLAGS,$(PKGS_CORE) $(PKGS_SIM) $(PKGS_LCM) gtest)
$(BUILD)/obj/apps/%.o: CXXFLAGS += $(call PKG_CFLAGS,$(PKGS_CORE) $(PKGS_SIM) $(PKGS_LCM))
$(BUILD)/obj/apps/%.o: CFLAGS += $(call PKG_CFLAGS,$(PKGS_LCM))
$(BUILD)/obj/sim_ode/%.o: CXXFLAGS += $(call PKG_CFLAGS,$(PKGS_LCM))

$(BUILD)/obj/%.o: %.cpp
	@mkdir -p $(@D)
	$(CXX) $(CPPFLAGS) $(CXXFLAGS) -c $< -o $@
$(BUILD)/obj/%.o: %.c
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(CFLAGS) -c $< -o $@

LIB_LINK_LIBS = $(call PKG_LIBS,$(PKGS_CORE)) $(SUITESPARSE_LIBS) -lpthread
$(LIB_SO): $(LIB_OBJS)
	@mkdir -p $(@D)
	$(CXX) -shared -Wl,-soname,$(LIB_SONAME) -Wl,--no-undefined -o $@ $^ $(LDFLAGS) $(LIB_LINK_LIBS)
	ln -sf libcheetahrpc.so.$(VERSION) $(BUILD)/lib/$(LIB_SONAME)
	ln -sf $(LIB_SONAME) $(BUILD)/lib/libcheetahrpc.so
$(LIB_A): $(LIB_OBJS)
	@mkdir -p $(@D); rm -f $@; ar rcs $@ $^
$(SIM_A): $(SIM_OBJS)
	@mkdir -p $(@D); rm -f $@; ar rcs $@ $^
$(LEGBOARD_A): $(LEGBOARD_OBJS)
	@mkdir -p $(@D); rm -f $@; ar rcs $@ $^
$(APP_A): $(APP_OBJS)
	@mkdir -p $(@D); rm -f $@; ar rcs $@ $^

$(BUILD)/lib/pkgconfig/cheetahrpc.pc: lib/cheetahrpc.pc.in Makefile
	@mkdir -p $(@D)
	sed -e 's|@PREFIX@|$(PREFIX)|g' -e 's|@VERSION@|$(VERSION)|g' -e 's|@LIBS_PRIVATE@|$(PC_LIBS_PRIVATE)|g' $< > $@

## all: build the library, every program (build/bin) and every test binary (the default)
all: lcmtypes $(LIB_SO) $(BUILD)/lib/pkgconfig/cheetahrpc.pc $(BINS) $(TEST_BINS)

# setup: installs what is missing (every other goal already did, while the Makefile was read)
## setup: install the missing Debian and Python packages (scripts/setup.sh)
setup:
	@bash scripts/setup.sh

## test: build, then run every test: GoogleTest binaries, test/python, test/scripts/*.sh (~15 min)
test: all
	@python3 scripts/run_tests.py --build $(BUILD) $(TEST_BINS)

## bench: build, then run every benchmark (CAN transport, periodic loop, ODE solvers, RPC solves and KKT solvers, CasADi)
bench: all
	@set -e; $(foreach n,$(BENCH_NAMES),echo "== $(BENCH_$(n))"; $(BENCH_$(n));)

# DEMO_ARGS: run_sim.sh options; lockstep by default (the simulator waits for the controller, so a loaded
# machine slows the run instead of changing it); `make demo DEMO_ARGS=` runs on the wall clock.
DEMO_ARGS ?= --lockstep
## demo: the multi-process simulation trotting a scripted demo (DEMO_ARGS: run_sim.sh options)
demo: all
	@bash scripts/run_sim.sh --build $(BUILD) --script config/operator/demo.yaml --summary $(DEMO_ARGS)

# The thesis experiments through cheetah-run on the sweep engine, two at a time, each row over 5 seeds ->
# docs/results.md, docs/plots/ (EXPERIMENTS_ARGS: e.g. --only 'push_*', --report-only, --jobs 1, --seeds 1,
# --scheduler tcp://HOST:PORT; see scripts/experiments.py, docs/experiments.md).
## experiments: the thesis experiments -> docs/results.md, docs/plots/ (EXPERIMENTS_ARGS)
experiments: $(BUILD)/bin/cheetah-run
	@python3 scripts/experiments.py --build $(BUILD) $(EXPERIMENTS_ARGS)

# The heuristic extraction of thesis chapter 4 through cheetah-run on the sweep engine, one run at a time:
# exploration staircases and validation randomized holds (forward, lateral, turning, combined), fits of every
# pair of the variable set V, candidates and verdicts -> build/extract/<robot>/ (report.md, candidates.json,
# png/); a rerun runs only missing runs and reuses the fits (EXTRACT_ARGS: e.g. --groups forward, --procs 2,
# --report-only; see scripts/extract.py, docs/extraction.md).  The loop of thesis Fig. 4-2 ("The loop" in
# docs/extraction.md): EXTRACT_ARGS="--write-heuristics FILE.yaml" writes the accepted relations as a heuristics
# file (provenance, a comment per parameter); EXTRACT_ARGS="--heuristics-file FILE.yaml" explores again with that
# file embedded (cheetah-run --heuristics-file) into build/extract/<robot>.<FILE>/.
EXTRACT_ROBOT ?= mini_cheetah
## extract: heuristic extraction (thesis ch. 4) -> build/extract/<robot>/ (EXTRACT_ROBOT, EXTRACT_ARGS)
extract: $(BUILD)/bin/cheetah-run
	@python3 scripts/extract.py --build $(BUILD) --robot $(EXTRACT_ROBOT) $(EXTRACT_ARGS)

# The viable operating regions of thesis 4.3 (Fig. 4-13) through cheetah-run on the sweep engine, two at a time:
# trotting at constant commands over the (vx, vy), (vx, yaw rate), (vy, yaw rate) planes out to the validation
# ranges, the heuristics added one at a time, 3 seeds a cell, grown from standing; the boundary rechecked with
# a fourth seed -> build/regions/<robot>/ (report.md, regions.json, regions.png); resumable: a rerun runs only
# what is missing (REGIONS_ARGS: e.g. --sets naive,full, --planes vx-vy, --report-only, --publish docs; see
# scripts/regions.py, docs/regions.md).
REGIONS_ROBOT ?= mini_cheetah
## regions: viable operating regions (thesis Fig. 4-13) -> build/regions/<robot>/ (REGIONS_ROBOT, REGIONS_ARGS)
regions: $(BUILD)/bin/cheetah-run
	@python3 scripts/regions.py --build $(BUILD) --robot $(REGIONS_ROBOT) $(REGIONS_ARGS)

# Gain tuning of thesis 5.4 through cheetah-run on the sweep engine, two at a time: every weight of Q and R
# swept in log steps out to the stability bounds found on the way, trotting at three steady setpoints, 2 seeds,
# scored by tracking and predicted-state error; coordinate passes until none moves a weight; the shipped and
# the tuned set scored again on new seeds; Fig. 5-6 -> build/gains/<robot>/ (report.md, gains.json,
# weights.yaml, fig56.png); resumable (GAINS_ARGS: e.g. --passes 1, --report-only, --publish docs; see
# scripts/gains.py, docs/gains.md).
GAINS_ROBOT ?= mini_cheetah
## gains: RPC weight tuning (thesis 5.4, Fig. 5-6) -> build/gains/<robot>/ (GAINS_ROBOT, GAINS_ARGS)
gains: $(BUILD)/bin/cheetah-run
	@python3 scripts/gains.py --build $(BUILD) --robot $(GAINS_ROBOT) $(GAINS_ARGS)

# The Python package (python/, docs/python.md) installed into a venv under the build folder, which records
# this build's library; then a smoke check.  Use it as $(BUILD)/python-venv/bin/python.
PYTHON_VENV := $(BUILD)/python-venv
## python: the Python package (python/) installed into build/python-venv, then a smoke check
python: $(LIB_SO)
	@test -x $(PYTHON_VENV)/bin/python || python3 -m venv $(PYTHON_VENV)
	CHEETAHRPC_BUILD_DIR=$(abspath $(BUILD)) $(PYTHON_VENV)/bin/python -m pip install -q --disable-pip-version-check ./python
	cd $(PYTHON_VENV) && env -u CHEETAHRPC_LIB bin/python -m cheetahrpc info

## install: install library, headers, pkg-config file, programs and config (PREFIX=..., DESTDIR=...)
install: all
	install -d $(DESTDIR)$(PREFIX)/lib $(DESTDIR)$(PREFIX)/lib/pkgconfig $(DESTDIR)$(PREFIX)/include $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/share/cheetahrpc
	install -m 0755 $(LIB_SO) $(DESTDIR)$(PREFIX)/lib/
	ln -sf libcheetahrpc.so.$(VERSION) $(DESTDIR)$(PREFIX)/lib/$(LIB_SONAME)
	ln -sf $(LIB_SONAME) $(DESTDIR)$(PREFIX)/lib/libcheetahrpc.so
	install -d $(DESTDIR)$(PREFIX)/include/cheetahrpc
	install -m 0644 lib/include/cheetahrpc.h $(DESTDIR)$(PREFIX)/include/
	install -m 0644 lib/include/cheetahrpc/*.h $(DESTDIR)$(PREFIX)/include/cheetahrpc/
	@# written for this PREFIX (the one in the build folder has the PREFIX of the build)
	sed -e 's|@PREFIX@|$(PREFIX)|g' -e 's|@VERSION@|$(VERSION)|g' -e 's|@LIBS_PRIVATE@|$(PC_LIBS_PRIVATE)|g' lib/cheetahrpc.pc.in > $(DESTDIR)$(PREFIX)/lib/pkgconfig/cheetahrpc.pc
	cp -r config $(DESTDIR)$(PREFIX)/share/cheetahrpc/
	$(if $(BINS),install -m 0755 $(BINS) $(DESTDIR)$(PREFIX)/bin/)

## clean: remove the build folder (build/, or BUILD=...)
clean:
	rm -rf $(BUILD)

## help: this list (a target is listed by a "## name: what it does" line above its rule, in any .mk file)
help:
	@sed -n 's/^## \([a-zA-Z0-9_-]*\): \(.*\)$$/\1\t\2/p' $(filter %Makefile %.mk,$(MAKEFILE_LIST)) | \
	  awk -F'\t' '{ printf "  make %-12s %s\n", $$1, $$2 }'

.PHONY: all setup test bench demo install clean help lcmtypes experiments extract regions gains python

-include $(LIB_OBJS:.o=.d) $(SIM_OBJS:.o=.d) $(LEGBOARD_OBJS:.o=.d) $(APP_OBJS:.o=.d) $(wildcard $(BUILD)/obj/test/*.d $(BUILD)/obj/test/*/*.d $(BUILD)/obj/apps/*/*.d)
