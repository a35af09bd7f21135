# mk/firmware.mk: the firmware core for a Cortex-M4 (make firmware), the
# golden vectors on an emulated Cortex-M4 (make target-test), and the
# cppcheck run over firmware/. See docs/firmware.md.
#
#   make firmware      build/arm/libfgfw-arm.a and the linked images, with
#                      text/data/bss, sizeof(nav_ctrl_t), the worst-case
#                      stack depth and the call graph; fails on soft-float,
#                      heap or printf-family symbols, recursion, indirect
#                      calls or unbounded frames
#                      the same for the checked build (build/arm/checked:
#                      the contracts of firmware/fw_assert.h compiled in)
#   make target-test   the golden vectors on the host and on
#                      qemu-system-arm -M mps2-an386; fails on any difference;
#                      then tests/target/run-contract.sh: the golden vectors
#                      on the checked core, and broken contracts stopping it
#
# Variables: FW_ARM_PREFIX (arm-none-eabi-), QEMU_SYSTEM_ARM,
# FW_ENTRY (the entry points the images keep), DEFAULT_RULES (the FCL file
# compiled in, mk/core.mk), GOLDEN_TIMEOUT (seconds for qemu, 120).

FW_ARM_PREFIX ?= arm-none-eabi-
FW_ARM_CC := $(FW_ARM_PREFIX)gcc
FW_ARM_AR := $(FW_ARM_PREFIX)ar
FW_ARM_NM := $(FW_ARM_PREFIX)nm
FW_ARM_SIZE := $(FW_ARM_PREFIX)size
FW_ARM_OBJDUMP := $(FW_ARM_PREFIX)objdump
QEMU_SYSTEM_ARM ?= qemu-system-arm
GOLDEN_TIMEOUT ?= 120

FW_ARM := $(BUILD)/arm
FW_ARM_ARCH := -mcpu=cortex-m4 -mthumb -mfloat-abi=soft
# Passes that cost flash at -Os here, each measured on the core image
# (docs/firmware.md: 8576 -> 8476 bytes of text together); -flto was
# larger (it inlines fx.c's saturating helpers back).
FW_ARM_SIZE_FLAGS := -fno-inline-functions-called-once -fno-move-loop-invariants -fno-ipa-modref \
	-fno-schedule-insns2 -fno-tree-loop-ivcanon -fno-if-conversion -fno-optimize-sibling-calls \
	-fno-caller-saves
FW_ARM_CFLAGS := $(FW_ARM_ARCH) -std=c11 -Os -g -ffreestanding -ffunction-sections -fdata-sections \
	$(FW_ARM_SIZE_FLAGS) -fstack-usage -fcallgraph-info=su $(WARN) $(FW_WARN) -I. -I$(BUILD)/gen
FW_LD_SCRIPT := firmware/target/mps2-an386.ld
FW_LDFLAGS := $(FW_ARM_ARCH) -nostartfiles -T $(FW_LD_SCRIPT) -Wl,--gc-sections \
	-Wl,--no-warn-rwx-segments
# The entry points an application calls; every global lcs_* function the
# core defines is added (firmware/lcs). Those not defined yet are skipped.
FW_ENTRY ?= nav_init nav_step nav_set_goal nav_default_def fz_eval

FW_ARM_OBJS := $(patsubst %.c,$(FW_ARM)/%.o,$(FW_SRCS))
FW_ARM_LIB := $(FW_ARM)/libfgfw-arm.a
FW_ARM_CI := $(FW_ARM_OBJS:.o=.ci)
FW_STARTUP_O := $(FW_ARM)/firmware/target/mps2_startup.o
FW_PROBE_O := $(FW_ARM)/firmware/target/fw_probe.o

.PHONY: fw-force
fw-force:

# Every object under build/arm/firmware: the core, the start-up code, the
# probe. -fstack-usage and -fcallgraph-info leave .su and .ci files beside
# each object.
$(FW_ARM)/firmware/%.o: firmware/%.c
	@mkdir -p $(@D)
	$(FW_ARM_CC) $(FW_ARM_CFLAGS) -MMD -MP -c $< -o $@

$(FW_ARM_LIB): $(FW_ARM_OBJS)
	@mkdir -p $(@D)
	rm -f $@ && $(FW_ARM_AR) rcs $@ $^

# ---- the default rule tables ----------------------------------------------
# $(DEFAULT_RULES_C): build/gen/default_rules.c, made by build/tools/fclc from
# $(DEFAULT_RULES) (the rule is in mk/core.mk), compiled for the target.
FW_RULES_C := $(DEFAULT_RULES_C)
FW_RULES_KIND := $(DEFAULT_RULES) compiled by fclc
FW_RULES_HOST_O := $(DEFAULT_RULES_HOST_O)
FW_RULES_O := $(FW_ARM)/rules/default_rules.o

$(FW_RULES_O): $(FW_RULES_C)
	@mkdir -p $(@D)
	$(FW_ARM_CC) $(FW_ARM_CFLAGS) -MMD -MP -c $< -o $@

# ---- the images --------------------------------------------------------------
# roots.txt: the controller's entry points the core defines, in FW_ENTRY
# order; lcs-roots.txt: those and the classifier system's (lcs_*), for the
# on-board-learning image (c).
$(FW_ARM)/lcs-roots.txt: $(FW_ARM)/roots.txt
	@{ cat $<; $(FW_ARM_NM) -g --defined-only $(FW_ARM_LIB) | awk '$$2 == "T" && $$3 ~ /^lcs_/ { print $$3 }' | sort -u; } > $@
$(FW_ARM)/roots.txt: $(FW_ARM_LIB) fw-force
	@$(FW_ARM_NM) -g --defined-only $(FW_ARM_LIB) | awk '$$2 == "T" { print $$3 }' | sort -u > $@.all
	@{ for s in $(FW_ENTRY); do if grep -qx "$$s" $@.all; then echo "$$s"; fi; done; } > $@.new
	@rm -f $@.all
	@test -s $@.new || { echo "firmware: none of $(FW_ENTRY) is defined in $(FW_ARM_LIB)" >&2; exit 1; }
	@cmp -s $@.new $@ && rm -f $@.new || mv $@.new $@

FW_ROOT_FLAGS = $$(sed 's/^/-Wl,--require-defined=/' $(FW_ARM)/roots.txt)
FW_RULES_ROOT_FLAGS = $$($(FW_ARM_NM) -g --defined-only $(FW_RULES_O) | \
	awk '$$2 ~ /^[DRBG]$$/ { print "-Wl,--require-defined=" $$3 }')

# The controller images (a), (b) and the bootable one defuzzify chains only:
# firmware/fuzzy/fz_defuzzify.c built with -DFZ_CHAIN_ONLY, linked as an
# object ahead of the archive, so that the archive's general fz_defuzzify
# (and with it the sweep, fz_defuzz.c) is never pulled in; nav_init refuses
# a rule base with another output (NAV_ERR_DEFUZZ). The classifier-system
# image (c), the golden and contract runners take the archive's general one.
# fz_infer.c likewise with -DFZ_GRID_ONLY: no rule scan, and nav_init
# refuses a rule base without a grid (NAV_ERR_GRID).
FW_CHAIN_SRC := firmware/fuzzy/fz_defuzzify.c firmware/fuzzy/fz_infer.c
FW_CHAIN_DEFS := -DFZ_CHAIN_ONLY -DFZ_GRID_ONLY
FW_CHAIN_O := $(patsubst firmware/fuzzy/%.c,$(FW_ARM)/chain-only/%.o,$(FW_CHAIN_SRC))
$(FW_ARM)/chain-only/%.o: firmware/fuzzy/%.c
	@mkdir -p $(@D)
	$(FW_ARM_CC) $(FW_ARM_CFLAGS) $(FW_CHAIN_DEFS) -MMD -MP -c $< -o $@

# (a) the core alone: no start-up code, the entry points as roots.
$(FW_ARM)/fgfw-core.elf: $(FW_CHAIN_O) $(FW_ARM_LIB) $(FW_ARM)/roots.txt $(FW_LD_SCRIPT)
	$(FW_ARM_CC) $(FW_LDFLAGS) -nostdlib -Wl,-e,$$(head -n 1 $(FW_ARM)/roots.txt) $(FW_ROOT_FLAGS) \
		-Wl,-Map=$@.map -o $@ $(FW_CHAIN_O) -Wl,--start-group $(FW_ARM_LIB) -lc -lgcc -Wl,--end-group
# (b) the core and the default rule tables.
$(FW_ARM)/fgfw-rules.elf: $(FW_CHAIN_O) $(FW_ARM_LIB) $(FW_RULES_O) $(FW_ARM)/roots.txt $(FW_LD_SCRIPT)
	$(FW_ARM_CC) $(FW_LDFLAGS) -nostdlib -Wl,-e,$$(head -n 1 $(FW_ARM)/roots.txt) $(FW_ROOT_FLAGS) \
		$(FW_RULES_ROOT_FLAGS) -Wl,-Map=$@.map -o $@ \
		$(FW_RULES_O) $(FW_CHAIN_O) -Wl,--start-group $(FW_ARM_LIB) -lc -lgcc -Wl,--end-group
# The same as a bootable image: vector table at 0 and the reset handler.
$(FW_ARM)/fgfw.elf: $(FW_STARTUP_O) $(FW_CHAIN_O) $(FW_ARM_LIB) $(FW_RULES_O) $(FW_ARM)/roots.txt $(FW_LD_SCRIPT)
	$(FW_ARM_CC) $(FW_LDFLAGS) -nostdlib $(FW_ROOT_FLAGS) $(FW_RULES_ROOT_FLAGS) -Wl,-Map=$@.map -o $@ \
		$(FW_STARTUP_O) $(FW_RULES_O) $(FW_CHAIN_O) -Wl,--start-group $(FW_ARM_LIB) -lc -lgcc -Wl,--end-group

# (c) the controller and the classifier system, for learning on board.
$(FW_ARM)/fgfw-lcs.elf: $(FW_ARM_LIB) $(FW_ARM)/lcs-roots.txt $(FW_LD_SCRIPT)
	$(FW_ARM_CC) $(FW_LDFLAGS) -nostdlib -Wl,-e,$$(head -n 1 $(FW_ARM)/roots.txt) \
		$$(sed 's/^/-Wl,--require-defined=/' $(FW_ARM)/lcs-roots.txt) \
		-Wl,-Map=$@.map -o $@ -Wl,--start-group $(FW_ARM_LIB) -lc -lgcc -Wl,--end-group

FW_IMAGES := $(FW_ARM)/fgfw-core.elf $(FW_ARM)/fgfw-rules.elf $(FW_ARM)/fgfw.elf $(FW_ARM)/fgfw-lcs.elf

# ---- the checked build -------------------------------------------------------
# The same core with its contracts compiled in (FW_CHECKED, the Makefile's
# -DFW_ASSERT_CHECKED; firmware/fw_assert.h), in build/arm/checked, linked as
# (a) and (c) with the reference handler firmware/target/fw_assert_stop.c:
# what the checks cost in flash and stack. The release figures above are
# the ones without them.
FW_ARMC := $(FW_ARM)/checked
FW_ARMC_OBJS := $(patsubst %.c,$(FW_ARMC)/%.o,$(FW_SRCS))
FW_ARMC_LIB := $(FW_ARMC)/libfgfw-arm.a
FW_ARMC_CI := $(FW_ARMC_OBJS:.o=.ci)
FW_ARMC_STOP_O := $(FW_ARMC)/firmware/target/fw_assert_stop.o

$(FW_ARMC)/firmware/%.o: firmware/%.c
	@mkdir -p $(@D)
	$(FW_ARM_CC) $(FW_ARM_CFLAGS) $(FW_CHECKED) -MMD -MP -c $< -o $@

$(FW_ARMC_LIB): $(FW_ARMC_OBJS)
	@mkdir -p $(@D)
	rm -f $@ && $(FW_ARM_AR) rcs $@ $^

FW_ARMC_CHAIN_O := $(patsubst firmware/fuzzy/%.c,$(FW_ARMC)/chain-only/%.o,$(FW_CHAIN_SRC))
$(FW_ARMC)/chain-only/%.o: firmware/fuzzy/%.c
	@mkdir -p $(@D)
	$(FW_ARM_CC) $(FW_ARM_CFLAGS) $(FW_CHECKED) $(FW_CHAIN_DEFS) -MMD -MP -c $< -o $@

$(FW_ARMC)/fgfw-core.elf: $(FW_ARMC_CHAIN_O) $(FW_ARMC_LIB) $(FW_ARMC_STOP_O) $(FW_ARM)/roots.txt $(FW_LD_SCRIPT)
	$(FW_ARM_CC) $(FW_LDFLAGS) -nostdlib -Wl,-e,$$(head -n 1 $(FW_ARM)/roots.txt) $(FW_ROOT_FLAGS) \
		-Wl,-Map=$@.map -o $@ $(FW_ARMC_STOP_O) $(FW_ARMC_CHAIN_O) \
		-Wl,--start-group $(FW_ARMC_LIB) -lc -lgcc -Wl,--end-group
$(FW_ARMC)/fgfw-lcs.elf: $(FW_ARMC_LIB) $(FW_ARMC_STOP_O) $(FW_ARM)/lcs-roots.txt $(FW_LD_SCRIPT)
	$(FW_ARM_CC) $(FW_LDFLAGS) -nostdlib -Wl,-e,$$(head -n 1 $(FW_ARM)/roots.txt) \
		$$(sed 's/^/-Wl,--require-defined=/' $(FW_ARM)/lcs-roots.txt) \
		-Wl,-Map=$@.map -o $@ $(FW_ARMC_STOP_O) -Wl,--start-group $(FW_ARMC_LIB) -lc -lgcc -Wl,--end-group

FW_ARMC_IMAGES := $(FW_ARMC)/fgfw-core.elf $(FW_ARMC)/fgfw-lcs.elf

firmware: $(FW_IMAGES) $(FW_PROBE_O) $(FW_ARMC_IMAGES)
	@echo "firmware: $(FW_ARM_CC) $$($(FW_ARM_CC) -dumpversion) $(FW_ARM_ARCH) -Os; rules: $(FW_RULES_KIND)"
	@firmware/target/check-symbols --nm $(FW_ARM_NM) --objdump $(FW_ARM_OBJDUMP) $(FW_IMAGES)
	@firmware/target/fw-report --size $(FW_ARM_SIZE) --nm $(FW_ARM_NM) \
		--core $(FW_ARM)/fgfw-core.elf --rules $(FW_ARM)/fgfw-rules.elf --image $(FW_ARM)/fgfw.elf \
		--probe $(FW_PROBE_O) --rules-kind "$(FW_RULES_KIND)" --entries "$$(tr '\n' ' ' < $(FW_ARM)/roots.txt)"
	@echo "firmware: (c) core + classifier system: $$($(FW_ARM_SIZE) -B $(FW_ARM)/fgfw-lcs.elf | awk 'NR == 2 { print "text " $$1 ", data " $$2 ", bss " $$3 }')  $(FW_ARM)/fgfw-lcs.elf"
	@tools/stack-depth --elf $(FW_ARM)/fgfw-lcs.elf --objdump $(FW_ARM_OBJDUMP) --limit 512 \
		--graph $(FW_ARM)/callgraph.txt $$(sed 's/^/--root /' $(FW_ARM)/lcs-roots.txt) $(FW_ARM_CI)
	@tools/stack-depth --elf $(FW_ARM)/fgfw-core.elf --objdump $(FW_ARM_OBJDUMP) --limit 512 --quiet-graph \
		--graph $(FW_ARM)/callgraph-core.txt $$(sed 's/^/--root /' $(FW_ARM)/roots.txt) \
		$(filter-out $(patsubst %.c,$(FW_ARM)/%.ci,$(FW_CHAIN_SRC)),$(FW_ARM_CI)) $(FW_CHAIN_O:.o=.ci) | \
		sed -n 's/^stack: worst case/stack (a) chain-only core: worst case/p'; test $${PIPESTATUS[0]} -eq 0
	@firmware/target/check-symbols --nm $(FW_ARM_NM) --objdump $(FW_ARM_OBJDUMP) $(FW_ARMC_IMAGES) | \
		sed 's/^check-symbols:/check-symbols (checked):/'; test $${PIPESTATUS[0]} -eq 0
	@rel=$$($(FW_ARM_SIZE) -B $(FW_ARM)/fgfw-core.elf | awk 'NR == 2 { print $$1 }'); \
	 chk=$$($(FW_ARM_SIZE) -B $(FW_ARMC)/fgfw-core.elf | awk 'NR == 2 { print $$1 " " $$2 " " $$3 }'); \
	 set -- $$chk; \
	 hnd=$$($(FW_ARM_NM) -S $(FW_ARMC)/fgfw-core.elf | awk '$$4 == "fw_assert_failed" { print $$2 }'); \
	 hnd=$$((16#$${hnd:-0})); \
	 lrel=$$($(FW_ARM_SIZE) -B $(FW_ARM)/fgfw-lcs.elf | awk 'NR == 2 { print $$1 }'); \
	 lchk=$$($(FW_ARM_SIZE) -B $(FW_ARMC)/fgfw-lcs.elf | awk 'NR == 2 { print $$1 }'); \
	 sites=$$($(FW_ARM_OBJDUMP) -d $(FW_ARMC)/fgfw-core.elf | grep -c 'bl.*<fw_assert_failed>'); \
	 echo "firmware: checked (FW_ASSERT_CHECKED): (a) core alone text $$1 (release $$rel, +$$(($$1 - rel))), data $$2, bss $$3, of which the handler $$hnd (firmware/target/fw_assert_stop.c); $$sites calls to it  $(FW_ARMC)/fgfw-core.elf"; \
	 echo "firmware: checked (FW_ASSERT_CHECKED): (c) core + classifier system text $$lchk (release $$lrel, +$$(($$lchk - lrel)))  $(FW_ARMC)/fgfw-lcs.elf"
	@tools/stack-depth --elf $(FW_ARMC)/fgfw-lcs.elf --objdump $(FW_ARM_OBJDUMP) --limit 512 --quiet-graph \
		--graph $(FW_ARMC)/callgraph.txt $$(sed 's/^/--root /' $(FW_ARM)/lcs-roots.txt) \
		$(FW_ARMC_CI) $(FW_ARMC_STOP_O:.o=.ci) | sed -n '/^stack: lcs_/!s/^stack:/stack (checked):/p'; \
		test $${PIPESTATUS[0]} -eq 0

# ---- golden vectors ----------------------------------------------------------
# The nav sequences need the controller and the real default tables.
GOLDEN_NAV := 1
GOLDEN_DEFS := $(if $(GOLDEN_NAV),-DGOLDEN_NAV=1)
GOLDEN_SRC := tests/target/golden.c
GOLDEN_DIR := $(FW_ARM)/target-test
GOLDEN_ARM_O := $(GOLDEN_DIR)/golden.o
GOLDEN_ARM_ELF := $(GOLDEN_DIR)/golden.elf
GOLDEN_HOST_BIN := $(BUILD)/host/target-test/golden
GOLDEN_ARM_RULES := $(if $(GOLDEN_NAV),$(FW_RULES_O))
GOLDEN_HOST_RULES := $(if $(GOLDEN_NAV),$(FW_RULES_HOST_O))
GOLDEN_WARN := -Wall -Wextra -Werror -Wconversion -Wshadow -Wstrict-prototypes -Wmissing-prototypes

$(GOLDEN_DIR)/golden.choice: fw-force
	@mkdir -p $(@D)
	@echo '$(GOLDEN_DEFS)' | cmp -s - $@ || echo '$(GOLDEN_DEFS)' > $@

# The target runner: newlib with rdimon (semihosting) for stdio, our own
# start-up code and linker script.
$(GOLDEN_ARM_O): $(GOLDEN_SRC) $(GOLDEN_DIR)/golden.choice
	@mkdir -p $(@D)
	$(FW_ARM_CC) $(FW_ARM_ARCH) -std=c11 -O2 -g -ffunction-sections -fdata-sections $(GOLDEN_WARN) \
		-I. -I$(BUILD)/gen $(GOLDEN_DEFS) -MMD -MP -c $< -o $@
$(GOLDEN_ARM_ELF): $(GOLDEN_ARM_O) $(FW_STARTUP_O) $(GOLDEN_ARM_RULES) $(FW_ARM_LIB) $(FW_LD_SCRIPT)
	$(FW_ARM_CC) $(FW_LDFLAGS) --specs=rdimon.specs -Wl,-Map=$@.map -o $@ \
		$(GOLDEN_ARM_O) $(FW_STARTUP_O) $(GOLDEN_ARM_RULES) $(FW_ARM_LIB)
# The host runner: the same source against the host core.
$(GOLDEN_HOST_BIN): $(GOLDEN_SRC) $(GOLDEN_DIR)/golden.choice $(GOLDEN_HOST_RULES) $(FW_HOST_LIB)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS_COMMON) $(GOLDEN_WARN) $(GOLDEN_DEFS) -o $@ $(GOLDEN_SRC) $(GOLDEN_HOST_RULES) $(FW_HOST_LIB)

# run-golden.sh runs both and diffs them; as a test (make test) it needs
# them built, so the script (a source file) gets them as prerequisites.
tests/target/run-golden.sh: $(GOLDEN_HOST_BIN) $(GOLDEN_ARM_ELF)

# ---- contracts on the target -------------------------------------------------
# Against the checked core (build/arm/checked) and the harness's handler
# (tests/target/fw_assert_harness.c): the golden runner again
# (golden-checked.elf: the checks must not change a bit, and no contract
# breaks on any vector) and contract.elf, whose cases break one contract
# each (tests/target/run-contract.sh).
CONTRACT_SRC := tests/target/contract.c
CONTRACT_ARM_O := $(GOLDEN_DIR)/contract.o
CONTRACT_ARM_ELF := $(GOLDEN_DIR)/contract.elf
HARNESS_ARM_O := $(GOLDEN_DIR)/fw_assert_harness.o
GOLDEN_CHECKED_ELF := $(GOLDEN_DIR)/golden-checked.elf

$(CONTRACT_ARM_O) $(HARNESS_ARM_O): $(GOLDEN_DIR)/%.o: tests/target/%.c
	@mkdir -p $(@D)
	$(FW_ARM_CC) $(FW_ARM_ARCH) -std=c11 -O2 -g -ffunction-sections -fdata-sections $(GOLDEN_WARN) \
		-I. -I$(BUILD)/gen -MMD -MP -c $< -o $@
$(CONTRACT_ARM_ELF): $(CONTRACT_ARM_O) $(HARNESS_ARM_O) $(FW_STARTUP_O) $(FW_RULES_O) $(FW_ARMC_LIB) \
                     $(FW_LD_SCRIPT)
	$(FW_ARM_CC) $(FW_LDFLAGS) --specs=rdimon.specs -Wl,-Map=$@.map -o $@ \
		$(CONTRACT_ARM_O) $(HARNESS_ARM_O) $(FW_STARTUP_O) $(FW_RULES_O) $(FW_ARMC_LIB)
$(GOLDEN_CHECKED_ELF): $(GOLDEN_ARM_O) $(HARNESS_ARM_O) $(FW_STARTUP_O) $(GOLDEN_ARM_RULES) $(FW_ARMC_LIB) \
                       $(FW_LD_SCRIPT)
	$(FW_ARM_CC) $(FW_LDFLAGS) --specs=rdimon.specs -Wl,-Map=$@.map -o $@ \
		$(GOLDEN_ARM_O) $(HARNESS_ARM_O) $(FW_STARTUP_O) $(GOLDEN_ARM_RULES) $(FW_ARMC_LIB)

tests/target/run-contract.sh: $(GOLDEN_HOST_BIN) $(GOLDEN_CHECKED_ELF) $(CONTRACT_ARM_ELF)

# The golden runner on the chain-only defuzzifier of the controller images
# (tests/target/run-chain.sh: the nav vectors must not change).
GOLDEN_CHAIN_ELF := $(GOLDEN_DIR)/golden-chain.elf
$(GOLDEN_CHAIN_ELF): $(GOLDEN_ARM_O) $(FW_STARTUP_O) $(GOLDEN_ARM_RULES) $(FW_CHAIN_O) $(FW_ARM_LIB) $(FW_LD_SCRIPT)
	$(FW_ARM_CC) $(FW_LDFLAGS) --specs=rdimon.specs -Wl,-Map=$@.map -o $@ \
		$(GOLDEN_ARM_O) $(FW_STARTUP_O) $(GOLDEN_ARM_RULES) $(FW_CHAIN_O) $(FW_ARM_LIB)
tests/target/run-chain.sh: $(GOLDEN_HOST_BIN) $(GOLDEN_CHAIN_ELF)

target-test: $(GOLDEN_HOST_BIN) $(GOLDEN_ARM_ELF) $(GOLDEN_CHECKED_ELF) $(CONTRACT_ARM_ELF) $(GOLDEN_CHAIN_ELF)
	@BUILD=$(BUILD) QEMU_SYSTEM_ARM=$(QEMU_SYSTEM_ARM) GOLDEN_TIMEOUT=$(GOLDEN_TIMEOUT) \
		tests/target/run-golden.sh
	@BUILD=$(BUILD) QEMU_SYSTEM_ARM=$(QEMU_SYSTEM_ARM) GOLDEN_TIMEOUT=$(GOLDEN_TIMEOUT) \
		ADDR2LINE=$(FW_ARM_PREFIX)addr2line tests/target/run-contract.sh
	@BUILD=$(BUILD) QEMU_SYSTEM_ARM=$(QEMU_SYSTEM_ARM) GOLDEN_TIMEOUT=$(GOLDEN_TIMEOUT) \
		tests/target/run-chain.sh

TESTS += tests/target/run-golden.sh tests/target/run-contract.sh tests/target/run-chain.sh \
         tests/target/run-cppcheck.sh

# The chain-only defuzzifier on the host (sanitized, contracts on), linked
# ahead of the sanitized core: tests/unit/test_fz_chain_only.c.
FW_SAN_CHAIN_O := $(patsubst firmware/fuzzy/%.c,$(BUILD)/san/chain-only/%.o,$(FW_CHAIN_SRC))
$(BUILD)/san/chain-only/%.o: firmware/fuzzy/%.c
	@mkdir -p $(@D)
	$(CC) $(CFLAGS_COMMON) $(FW_WARN) $(FW_CHECKED) $(SAN) $(FW_CHAIN_DEFS) -MMD -MP -c $< -o $@
$(BUILD)/tests/test_fz_chain_only: $(BUILD)/san/tests/unit/test_fz_chain_only.o $(FW_SAN_CHAIN_O) \
                                   $(DEFAULT_RULES_SAN_O) $(FW_SAN_LIB)
	@mkdir -p $(@D)
	$(CC) $(SAN) -o $@ $^ -lcmocka -lm
TESTS += $(BUILD)/tests/test_fz_chain_only
