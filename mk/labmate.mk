# mk/labmate.mk: the Labmate's CAN backend (hal/labmate, docs/labmate-can.md),
# its fgctl backend and the simulator's emulated Labmate.
#
#   build/{host,san}/liblabmate.a  the frame codec, SLCAN reader, the two
#                                  transports (SocketCAN, SLCAN), the PC's
#                                  protocol engine and the hal_ops backend
#   fgctl --hal labmate DEV        app/fgctl/fgctl_hal_labmate.c, through
#                                  FGCTL_EXTRA_LIBS / FGCTL_EXTRA_LDLIBS
#   ./sim --world W --labmate R    host/simulator/sim_labmate.c, sim_cmd_labmate.c
#                                  (+ the codec and the SLCAN reader), added to
#                                  ./sim by mk/sim.mk through $(LABMATE_SIM_SRCS)
#   tests: tests/unit/test_labmate_*.c, tests/e2e/labmate_*.sh
#   fuzz:  build/fuzz/fuzz_slcan (make fuzz)
# (mk/labmate.mk is read before mk/sim.mk: paths of sim.mk's libraries are
# spelled out here, not taken from its variables.)

LABMATE_SRCS := hal/labmate/lm_codec.c hal/labmate/lm_slcan.c hal/labmate/lm_link.c \
                hal/labmate/lm_slcan_port.c hal/labmate/lm_slcan_poll.c hal/labmate/lm_socketcan.c hal/labmate/lm_engine.c \
                hal/labmate/hal_labmate.c
LABMATE_HOST_LIB := $(BUILD)/host/liblabmate.a
LABMATE_SAN_LIB := $(BUILD)/san/liblabmate.a
LABMATE_LDLIBS := $(shell pkg-config --libs libsocketcan 2>/dev/null || echo -lsocketcan)

$(LABMATE_HOST_LIB): $(patsubst %.c,$(BUILD)/host/%.o,$(LABMATE_SRCS))
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^
$(LABMATE_SAN_LIB): $(patsubst %.c,$(BUILD)/san/%.o,$(LABMATE_SRCS))
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^

# fgctl --hal labmate
FGCTL_EXTRA_LIBS += $(LABMATE_HOST_LIB)
FGCTL_EXTRA_LDLIBS += $(LABMATE_LDLIBS)
$(BUILD)/bin/fgctl: $(LABMATE_HOST_LIB)

# ./sim --world W --labmate ROBOT: appended to SIM_MAIN_SRCS by mk/sim.mk.
LABMATE_SIM_SRCS := host/simulator/sim_labmate.c host/simulator/sim_cmd_labmate.c \
                    hal/labmate/lm_codec.c hal/labmate/lm_slcan.c

# ---- tests (cmocka, sanitizers) ----
# The pure parts: codec, SLCAN reader, SocketCAN's filters and conversions,
# the PC's protocol engine on a synthetic clock.
LABMATE_UNIT := codec slcan poll socketcan engine
LABMATE_UNIT_BINS := $(patsubst %,$(BUILD)/tests/test_labmate_%,$(LABMATE_UNIT))
$(LABMATE_UNIT_BINS): $(BUILD)/tests/test_labmate_%: $(BUILD)/san/tests/unit/test_labmate_%.o \
                      $(LABMATE_SAN_LIB) $(BUILD)/san/libhal.a $(AW_SAN_LIB)
	@mkdir -p $(@D)
	$(CC) $(SAN) -o $@ $^ -lcmocka $(LABMATE_LDLIBS) -lm
TESTS += $(LABMATE_UNIT_BINS)

# The controller's sensor groups for the Labmate (host/control's ctl_sectors).
$(BUILD)/tests/test_labmate_groups: $(BUILD)/san/tests/unit/test_labmate_groups.o $(CTL_SAN_LIB) \
                                    $(DEFAULT_RULES_SAN_O) $(BUILD)/san/librules.a \
                                    $(BUILD)/san/libhal.a $(FW_SAN_LIB) $(AW_SAN_LIB)
	@mkdir -p $(@D)
	$(CC) $(SAN) -o $@ $^ -lcmocka -lm
TESTS += $(BUILD)/tests/test_labmate_groups

# The emulated Labmate against the PC's engine, in simulated time.
$(BUILD)/tests/test_labmate_emu: $(BUILD)/san/tests/unit/test_labmate_emu.o \
                                 $(BUILD)/san/host/simulator/sim_labmate.o $(LABMATE_SAN_LIB) \
                                 $(BUILD)/san/libsim.a $(BUILD)/san/libhal.a $(AW_SAN_LIB)
	@mkdir -p $(@D)
	$(CXX) $(SAN) -o $@ $^ -lcmocka $(LABMATE_LDLIBS) -lbox2d -lm
TESTS += $(BUILD)/tests/test_labmate_emu

# The backend over SLCAN against the emulated Labmate on a pty, in real time
# (a thread runs the emulator as ./sim --labmate does).
$(BUILD)/tests/test_labmate_hal: $(BUILD)/san/tests/unit/test_labmate_hal.o \
                                 $(BUILD)/san/host/simulator/sim_labmate.o $(LABMATE_SAN_LIB) \
                                 $(BUILD)/san/libsim.a $(BUILD)/san/libhal.a $(AW_SAN_LIB)
	@mkdir -p $(@D)
	$(CXX) $(SAN) -o $@ $^ -lcmocka $(LABMATE_LDLIBS) -lbox2d -lpthread -lm
TESTS += $(BUILD)/tests/test_labmate_hal

# ---- the SLCAN reader and frame decoder's libFuzzer target (make fuzz) ----
LABMATE_FUZZ_SRCS := hal/labmate/lm_codec.c hal/labmate/lm_slcan.c hal/labmate/lm_engine.c \
                     hal/hal_robot.c tests/fuzz/fuzz_slcan.c
LABMATE_FUZZ_OBJS := $(patsubst %.c,$(BUILD)/fuzz/labmate/%.o,$(LABMATE_FUZZ_SRCS))
$(BUILD)/fuzz/labmate/%.o: %.c
	@mkdir -p $(@D)
	clang -std=c11 -g -O1 $(WARN) -I. -I$(BUILD)/gen -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE \
	      -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -c $< -o $@
$(BUILD)/fuzz/fuzz_slcan: $(LABMATE_FUZZ_OBJS)
	clang -fsanitize=fuzzer,address,undefined $^ -o $@ -lm
FUZZERS += $(BUILD)/fuzz/fuzz_slcan

# End to end (they run ./sim and ./fgctl, which make test builds; SIM= and
# FGCTL= point them elsewhere): the command lines, a drive to the goal over
# SLCAN on a pty, and the faults.
TESTS += tests/e2e/labmate_cli.sh tests/e2e/labmate_drive.sh tests/e2e/labmate_faults.sh \
         tests/e2e/labmate_noise.sh tests/e2e/labmate_adapter.sh tests/e2e/labmate_svc.sh
# --log and --pose-lcm on the Labmate (the log reader and localiser: test_svc)
tests/e2e/labmate_svc.sh: $(BUILD)/tests/test_svc

.PHONY: labmate-test
labmate-test: $(LABMATE_UNIT_BINS) $(BUILD)/tests/test_labmate_groups $(BUILD)/tests/test_labmate_emu \
              $(BUILD)/tests/test_labmate_hal $(BUILD)/tests/test_svc sim fgctl
	@tools/run-tests $(LABMATE_UNIT_BINS) $(BUILD)/tests/test_labmate_groups \
	    $(BUILD)/tests/test_labmate_emu $(BUILD)/tests/test_labmate_hal \
	    tests/e2e/labmate_cli.sh tests/e2e/labmate_drive.sh tests/e2e/labmate_faults.sh \
	    tests/e2e/labmate_noise.sh tests/e2e/labmate_adapter.sh tests/e2e/labmate_svc.sh
