# mk/core.mk: the default rule tables, fgctl, and the core's unit tests.

# The FCL file compiled into fgctl and the firmware image as the default
# controller (make DEFAULT_RULES=learned.fcl to build with other rules).
DEFAULT_RULES ?= rules/expert.fcl
DEFAULT_RULES_C := $(BUILD)/gen/default_rules.c
GENERATED += $(DEFAULT_RULES_C)

$(DEFAULT_RULES_C): $(DEFAULT_RULES) $(BUILD)/tools/fclc
	@mkdir -p $(@D)
	$(BUILD)/tools/fclc $(DEFAULT_RULES) -o $@ --prefix nav_default

DEFAULT_RULES_HOST_O := $(BUILD)/host/$(BUILD)/gen/default_rules.o
DEFAULT_RULES_SAN_O := $(BUILD)/san/$(BUILD)/gen/default_rules.o

# Core unit tests: tests/unit/test_<name>.c for each name below, built with
# the sanitizers against the firmware core and the default tables.
CORE_TESTS := fx fx_div fz_term fz_infer fz_defuzz nav_group nav_range nav_select nav_drive nav_step \
              nav_guard nav_guard_out fw_assert
CORE_TEST_BINS := $(patsubst %,$(BUILD)/tests/test_%,$(CORE_TESTS))
TESTS += $(CORE_TEST_BINS)

$(CORE_TEST_BINS): $(BUILD)/tests/test_%: $(BUILD)/san/tests/unit/test_%.o $(DEFAULT_RULES_SAN_O) $(FW_SAN_LIB)
	@mkdir -p $(@D)
	$(CC) $(SAN) -o $@ $^ -lcmocka -lm

# The default rule file as text, so fgctl can name its variables.
DEFAULT_FCL_C := $(BUILD)/gen/default_fcl.c
$(DEFAULT_FCL_C): $(DEFAULT_RULES) tools/embed-text
	@mkdir -p $(@D)
	tools/embed-text fgctl_default_fcl $(DEFAULT_RULES) $@

# The hand-written expert rules as text: the paper's controller
# (trainer eval --paper) runs them when no --rules is given, whatever
# DEFAULT_RULES is.
HAND_RULES := rules/expert-hand.fcl
HAND_FCL_C := $(BUILD)/gen/hand_fcl.c
GENERATED += $(HAND_FCL_C)
$(HAND_FCL_C): $(HAND_RULES) tools/embed-text
	@mkdir -p $(@D)
	tools/embed-text fgctl_hand_fcl $(HAND_RULES) $@

# The shared control loop (host/control): robot description + rules ->
# controller, and read -> nav_step -> write against any HAL.
CTL_SRCS := $(wildcard host/control/*.c)
CTL_HOST_LIB := $(BUILD)/host/libctl.a
CTL_SAN_LIB := $(BUILD)/san/libctl.a
$(CTL_HOST_LIB): $(patsubst %.c,$(BUILD)/host/%.o,$(CTL_SRCS))
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^
$(CTL_SAN_LIB): $(patsubst %.c,$(BUILD)/san/%.o,$(CTL_SRCS))
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^

# fgctl: the controller program. Backends add their libraries to
# FGCTL_EXTRA_LIBS (and FGCTL_EXTRA_LDLIBS for system libraries, with
# FGCTL_LINK = $(CXX) when one is C++) and list them as prerequisites of
# $(BUILD)/bin/fgctl in their own fragment.
FGCTL_SRCS := $(wildcard app/fgctl/*.c)
FGCTL_OBJS := $(patsubst %.c,$(BUILD)/host/%.o,$(FGCTL_SRCS)) \
              $(BUILD)/host/$(DEFAULT_FCL_C:.c=.o) $(DEFAULT_RULES_HOST_O)
FGCTL_LIBS = $(CTL_HOST_LIB) $(FGCTL_EXTRA_LIBS) $(BUILD)/host/libhal.a $(BUILD)/host/librules.a \
             $(FW_HOST_LIB) $(AW_HOST_LIB)
$(BUILD)/bin/fgctl: $(FGCTL_OBJS) $(CTL_HOST_LIB) $(BUILD)/host/libhal.a $(BUILD)/host/librules.a \
                    $(FW_HOST_LIB) $(AW_HOST_LIB)
	@mkdir -p $(@D)
	$(FGCTL_LINK) -o $@ $(FGCTL_OBJS) $(FGCTL_LIBS) $(FGCTL_EXTRA_LDLIBS) -lm
FGCTL_LINK ?= $(CC)
fgctl: $(BUILD)/bin/fgctl
	cp $< $@
BINS += fgctl

# End-to-end tests of the programs (shell scripts, each one test).
TESTS += tests/e2e/fgctl_infer.sh

# The expert file's own test needs the rule reader too.
$(BUILD)/tests/test_expert: $(BUILD)/san/tests/unit/test_expert.o $(DEFAULT_RULES_SAN_O) $(BUILD)/san/librules.a $(FW_SAN_LIB) \
                           $(AW_SAN_LIB)
	@mkdir -p $(@D)
	$(CC) $(SAN) -o $@ $^ -lcmocka -lm
TESTS += $(BUILD)/tests/test_expert

# The control loop against the in-process simulator.
$(BUILD)/tests/test_ctl_sim: $(BUILD)/san/tests/unit/test_ctl_sim.o $(CTL_SAN_LIB) $(DEFAULT_RULES_SAN_O) \
                             $(BUILD)/san/libsim.a $(BUILD)/san/libhal.a $(BUILD)/san/librules.a $(FW_SAN_LIB) \
                             $(AW_SAN_LIB)
	@mkdir -p $(@D)
	$(CXX) $(SAN) -o $@ $^ -lcmocka -lbox2d -lm
TESTS += $(BUILD)/tests/test_ctl_sim

# The control loop's timing counters on a scripted backend with its own clock.
$(BUILD)/tests/test_ctl_loop: $(BUILD)/san/tests/unit/test_ctl_loop.o $(CTL_SAN_LIB) $(DEFAULT_RULES_SAN_O) \
                              $(BUILD)/san/libhal.a $(BUILD)/san/librules.a $(FW_SAN_LIB) $(AW_SAN_LIB)
	@mkdir -p $(@D)
	$(CC) $(SAN) -o $@ $^ -lcmocka -lm
TESTS += $(BUILD)/tests/test_ctl_loop

# The guard's configuration from robot descriptions.
$(BUILD)/tests/test_ctl_guard: $(BUILD)/san/tests/unit/test_ctl_guard.o $(CTL_SAN_LIB) $(DEFAULT_RULES_SAN_O) \
                               $(BUILD)/san/libhal.a $(BUILD)/san/librules.a $(FW_SAN_LIB) $(AW_SAN_LIB)
	@mkdir -p $(@D)
	$(CC) $(SAN) -o $@ $^ -lcmocka -lm
TESTS += $(BUILD)/tests/test_ctl_guard

# The controller's state for the live view (ctl_state.c): against the
# firmware's inference; the rule text from the built-in file's names.
$(BUILD)/tests/test_ctl_state: $(BUILD)/san/tests/unit/test_ctl_state.o $(CTL_SAN_LIB) $(DEFAULT_RULES_SAN_O) \
                               $(BUILD)/san/$(DEFAULT_FCL_C:.c=.o) $(BUILD)/san/libhal.a $(BUILD)/san/librules.a \
                               $(FW_SAN_LIB) $(AW_SAN_LIB)
	@mkdir -p $(@D)
	$(CC) $(SAN) -o $@ $^ -lcmocka -lm
TESTS += $(BUILD)/tests/test_ctl_state
