# fgctl: the top-level build. Each part of the tree has its own fragment
# (*.mk) that appends to the lists below; this file holds the common rules.
#
#   make            everything for the host
#   make sim        the simulator side: ./sim, ./trainer, ./fgctl
#   make test       every test suite; ends with "N passed, N failed"
#   make firmware   the core for a Cortex-M4, with its sizes and stack depth
#   make target-test  golden vectors on an emulated Cortex-M4 (qemu)
#   make bench      benchmark figures
#   make fuzz       every fuzz target for a fixed time
#   make fuzz-long  every fuzz target to 10 M executions (FUZZ_RUNS)
#   make deps       install the Debian packages the build needs

.DEFAULT_GOAL := all
SHELL := /bin/bash

BUILD ?= build
CC ?= cc
CXX ?= c++
ifeq ($(origin CC),default)
CC := gcc
endif
ifeq ($(origin CXX),default)
CXX := g++
endif

WARN := -Wall -Wextra -Werror
CFLAGS_COMMON := -std=c11 -g -O2 $(WARN) -I. -I$(BUILD)/gen -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE
CXXFLAGS_COMMON := -std=c++17 -g -O2 $(WARN) -I. -I$(BUILD)/gen
FW_WARN := -Wconversion -Wshadow -Wstrict-prototypes -Wmissing-prototypes
SAN := -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all

# Host objects: build/host/<path>.o; sanitized ones: build/san/<path>.o.
# The controller core is the hot path of every host program (and of the
# benchmarks against fuzzylite): -O3 there. The M4 build is -Os
# (mk/firmware.mk); both give the same bits (make target-test).
# The sanitized core checks its contracts (firmware/fw_assert.h): a broken
# one aborts through hal/fw_assert_host.c, which is in
# build/san/libfgfw.a; the -O3 core does not (release).
FW_HOST_OPT := -O3
FW_CHECKED := -DFW_ASSERT_CHECKED
$(BUILD)/host/firmware/%.o: firmware/%.c
	@mkdir -p $(@D)
	$(CC) $(CFLAGS_COMMON) $(FW_HOST_OPT) $(FW_WARN) -MMD -MP -c $< -o $@
$(BUILD)/san/firmware/%.o: firmware/%.c
	@mkdir -p $(@D)
	$(CC) $(CFLAGS_COMMON) $(FW_WARN) $(FW_CHECKED) $(SAN) -MMD -MP -c $< -o $@
$(BUILD)/host/%.o: %.c
	@mkdir -p $(@D)
	$(CC) $(CFLAGS_COMMON) -MMD -MP -c $< -o $@
$(BUILD)/san/%.o: %.c
	@mkdir -p $(@D)
	$(CC) $(CFLAGS_COMMON) $(SAN) -MMD -MP -c $< -o $@
$(BUILD)/host/%.o: %.cpp
	@mkdir -p $(@D)
	$(CXX) $(CXXFLAGS_COMMON) -MMD -MP -c $< -o $@
$(BUILD)/san/%.o: %.cpp
	@mkdir -p $(@D)
	$(CXX) $(CXXFLAGS_COMMON) $(SAN) -MMD -MP -c $< -o $@

# Lists the fragments append to.
BINS :=          # programs at the repository root (./fgctl, ./sim, ./trainer)
TESTS :=         # test commands run by make test (cmocka binaries or scripts)
BENCHES :=       # benchmark commands run by make bench
FUZZERS :=       # libFuzzer binaries run by make fuzz
GENERATED :=     # generated sources that must exist before compiling

FW_SRCS := $(wildcard firmware/fixed/*.c firmware/fuzzy/*.c firmware/nav/*.c firmware/lcs/*.c)
FW_HOST_LIB := $(BUILD)/host/libfgfw.a
FW_SAN_LIB := $(BUILD)/san/libfgfw.a

$(FW_HOST_LIB): $(patsubst %.c,$(BUILD)/host/%.o,$(FW_SRCS))
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^
FW_SAN_HANDLER := hal/fw_assert_host.c
$(FW_SAN_LIB): $(patsubst %.c,$(BUILD)/san/%.o,$(FW_SRCS) $(FW_SAN_HANDLER))
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^

# host/io, linked by programs of every fragment, after their own libraries
# (it needs only libc): the atomic writer (aw_ prefix), through which every
# file a host program writes goes, the number parser (num_ prefix) of
# command lines and text files, and the clock, serial lines and waits
# (hio_ prefix) that the robot backends, their emulators, the tests and
# the benchmarks share. Here, not in a fragment, for that reason.
# AW_*_LIB is its name on every link line.
AW_SRCS := host/io/aw.c host/io/aw_path.c host/io/num.c $(wildcard host/io/hio_*.c)
AW_HOST_LIB := $(BUILD)/host/libaw.a
AW_SAN_LIB := $(BUILD)/san/libaw.a
$(patsubst %.c,$(BUILD)/host/%.o,$(AW_SRCS)) $(patsubst %.c,$(BUILD)/san/%.o,$(AW_SRCS)): \
    CFLAGS_COMMON += -Wshadow -Wstrict-prototypes -Wmissing-prototypes
$(AW_HOST_LIB): $(patsubst %.c,$(BUILD)/host/%.o,$(AW_SRCS))
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^
$(AW_SAN_LIB): $(patsubst %.c,$(BUILD)/san/%.o,$(AW_SRCS))
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^

# `make sim` and `make test` install what the build needs first: here,
# before the fragments are read, because they ask pkg-config for the flags
# of installed packages (mk/render.mk, mk/labmate.mk) as they are read.
ifneq ($(filter sim test,$(MAKECMDGOALS)),)
DEPS_FAILED := $(shell tools/deps install >&2 || echo failed)
ifneq ($(DEPS_FAILED),)
$(error make deps failed: see the message above)
endif
endif

include $(sort $(wildcard mk/*.mk))

.PHONY: all sim test unit-test firmware target-test bench fuzz fuzz-long deps deps-check clean experiments
all: deps-check $(BINS)
# ./sim is one of BINS; mk/sim.mk's recipe for `sim` puts it in place.
sim: $(filter-out sim,$(BINS))

test: $(BINS) $(TESTS)
	@tools/run-tests $(TESTS)

bench: deps-check $(BINS) $(BENCHES)
	@for b in $(BENCHES); do echo "== $$b"; $$b || exit 1; done

# Each fuzzer runs FUZZ_SECONDS on its seed corpus, tests/fuzz/corpus/<name>.
FUZZ_SECONDS ?= 60
fuzz: deps-check $(FUZZERS)
	@tools/run-fuzz $(FUZZ_SECONDS) $(FUZZERS)

# Every fuzzer, one after the other, to FUZZ_RUNS executions (docs/fuzzing.md
# has the counts and results of a run); fails if any crashed or leaked.
FUZZ_RUNS ?= 10000000
fuzz-long: deps-check $(FUZZERS)
	@tools/run-fuzz-long $(FUZZ_RUNS) $(FUZZERS)

deps:
	@tools/deps install

deps-check:
	@tools/deps check

clean:
	rm -rf $(BUILD) $(BINS)

-include $(shell find $(BUILD) -name '*.d' 2>/dev/null)
