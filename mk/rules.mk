# mk/rules.mk: host/rules (FCL reader and writer, FLL exporter, C table
# compiler) as build/{host,san}/librules.a, the compiler build/tools/fclc,
# the cmocka tests and the fuzz_fcl libFuzzer target.

RULES_SRCS := $(filter-out host/rules/fclc_main.c,$(wildcard host/rules/*.c))
RULES_HOST_OBJS := $(patsubst %.c,$(BUILD)/host/%.o,$(RULES_SRCS))
RULES_SAN_OBJS := $(patsubst %.c,$(BUILD)/san/%.o,$(RULES_SRCS))
RULES_HOST_LIB := $(BUILD)/host/librules.a
RULES_SAN_LIB := $(BUILD)/san/librules.a
FCLC := $(BUILD)/tools/fclc
RULES_WARN := -Wshadow -Wstrict-prototypes -Wmissing-prototypes

$(RULES_HOST_OBJS) $(RULES_SAN_OBJS) $(BUILD)/host/host/rules/fclc_main.o: CFLAGS_COMMON += $(RULES_WARN)

$(RULES_HOST_LIB): $(RULES_HOST_OBJS)
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^
$(RULES_SAN_LIB): $(RULES_SAN_OBJS)
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^

$(FCLC): $(BUILD)/host/host/rules/fclc_main.o $(RULES_HOST_LIB) $(FW_HOST_LIB) $(AW_HOST_LIB)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS_COMMON) $^ -o $@

all: $(FCLC)

# C tables generated from every valid test file, compiled as firmware code
# (host with the sanitizers, and Cortex-M4) to prove the emitter's output
# builds cleanly; the ones from nav.fcl are linked into test_rb_c.
RULES_ARM_CC ?= arm-none-eabi-gcc
RULES_ARM_FLAGS := -std=c11 -O2 $(WARN) $(FW_WARN) -mcpu=cortex-m4 -mthumb -mfloat-abi=soft \
                   -ffreestanding -I. -I$(BUILD)/gen
RULES_FCL_DATA := $(wildcard tests/data/fcl/*.fcl)
RULES_GEN := $(patsubst tests/data/fcl/%.fcl,$(BUILD)/gen/rules/%_tables.c,$(RULES_FCL_DATA))
RULES_GEN_HOST_OBJS := $(patsubst $(BUILD)/gen/%.c,$(BUILD)/san/gen/%.o,$(RULES_GEN))
RULES_GEN_ARM_OBJS := $(patsubst $(BUILD)/gen/%.c,$(BUILD)/arm/gen/%.o,$(RULES_GEN))
GENERATED += $(RULES_GEN) $(BUILD)/gen/rules/nav_tables.h

$(BUILD)/gen/rules/%_tables.c: tests/data/fcl/%.fcl $(FCLC)
	@mkdir -p $(@D)
	$(FCLC) $< -o $@ --prefix $*
$(BUILD)/gen/rules/%_tables.h: tests/data/fcl/%.fcl $(FCLC)
	@mkdir -p $(@D)
	$(FCLC) $< -o $@ --prefix $*
$(BUILD)/san/gen/rules/%.o: $(BUILD)/gen/rules/%.c
	@mkdir -p $(@D)
	$(CC) $(CFLAGS_COMMON) $(FW_WARN) $(SAN) -c $< -o $@
$(BUILD)/arm/gen/rules/%.o: $(BUILD)/gen/rules/%.c
	@mkdir -p $(@D)
	$(RULES_ARM_CC) $(RULES_ARM_FLAGS) -c $< -o $@

# Tests (sanitizers), run from the repository root.
RULES_TEST_NAMES := test_rb_read test_rb_write test_rb_fll test_rb_c
RULES_TESTS := $(patsubst %,$(BUILD)/tests/%,$(RULES_TEST_NAMES))
RULES_TEST_LIBS := $(RULES_SAN_LIB) $(FW_SAN_LIB) $(AW_SAN_LIB)

$(BUILD)/san/tests/unit/test_rb_c.o: $(BUILD)/gen/rules/nav_tables.h
$(BUILD)/san/tests/unit/test_rb_c.o: CFLAGS_COMMON += -DFCLC_PATH='"$(FCLC)"'

$(BUILD)/tests/test_rb_read $(BUILD)/tests/test_rb_write $(BUILD)/tests/test_rb_fll: \
$(BUILD)/tests/%: $(BUILD)/san/tests/unit/%.o $(RULES_TEST_LIBS)
	@mkdir -p $(@D)
	$(CC) $(SAN) $< $(RULES_TEST_LIBS) -lcmocka -o $@

$(BUILD)/tests/test_rb_c: $(BUILD)/san/tests/unit/test_rb_c.o $(BUILD)/san/gen/rules/nav_tables.o \
                          $(RULES_TEST_LIBS) $(RULES_GEN_HOST_OBJS) $(RULES_GEN_ARM_OBJS) $(FCLC)
	@mkdir -p $(@D)
	$(CC) $(SAN) $< $(BUILD)/san/gen/rules/nav_tables.o $(RULES_TEST_LIBS) -lcmocka -o $@

TESTS += $(RULES_TESTS)

# libFuzzer target: the firmware and rules sources built with clang.
RULES_FUZZ_CC ?= clang
RULES_FUZZ_FLAGS := -std=c11 -g -O1 $(WARN) -I. -I$(BUILD)/gen -D_POSIX_C_SOURCE=200809L \
                    -D_DEFAULT_SOURCE -fsanitize=fuzzer-no-link,address,undefined \
                    -fno-sanitize-recover=all
RULES_FUZZ_SRCS := $(filter firmware/fixed/% firmware/fuzzy/%,$(FW_SRCS)) $(RULES_SRCS) $(AW_SRCS) tests/fuzz/fuzz_fcl.c
RULES_FUZZ_OBJS := $(patsubst %.c,$(BUILD)/fuzz/rules/%.o,$(RULES_FUZZ_SRCS))

$(BUILD)/fuzz/rules/%.o: %.c
	@mkdir -p $(@D)
	$(RULES_FUZZ_CC) $(RULES_FUZZ_FLAGS) -MMD -MP -c $< -o $@
$(BUILD)/fuzz/fuzz_fcl: $(RULES_FUZZ_OBJS)
	@mkdir -p $(@D)
	$(RULES_FUZZ_CC) -fsanitize=fuzzer,address,undefined $^ -o $@

FUZZERS += $(BUILD)/fuzz/fuzz_fcl

# libFuzzer target for fgctl infer's CSV reader (app/fgctl/infer_csv.c),
# with the rules and core objects above and the built-in rule text.
INFER_FUZZ_OBJS := $(BUILD)/fuzz/rules/app/fgctl/infer_csv.o $(BUILD)/fuzz/rules/tests/fuzz/fuzz_infer_csv.o \
                   $(BUILD)/fuzz/gen/default_fcl.o $(filter-out %/fuzz_fcl.o,$(RULES_FUZZ_OBJS))
$(BUILD)/fuzz/gen/default_fcl.o: $(DEFAULT_FCL_C)
	@mkdir -p $(@D)
	$(RULES_FUZZ_CC) $(RULES_FUZZ_FLAGS) -c $< -o $@
$(BUILD)/fuzz/fuzz_infer_csv: $(INFER_FUZZ_OBJS)
	@mkdir -p $(@D)
	$(RULES_FUZZ_CC) -fsanitize=fuzzer,address,undefined $^ -o $@
FUZZERS += $(BUILD)/fuzz/fuzz_infer_csv

.PHONY: rules-test
rules-test: $(RULES_TESTS)
	@tools/run-tests $(RULES_TESTS)
