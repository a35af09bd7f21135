# mk/p2os.mk: the Pioneer P2OS backend (hal/p2os, docs/p2os.md), its
# emulator in ./sim (--p2os), the tests and the packet-parser fuzzer.
#
#   build/{host,san}/libp2os.a     hal/p2os: packets, commands, SIPs, the protocol
#                                  engine, serial/TCP links, the hal_ops backend
#   fgctl --hal p2os DEVICE        app/fgctl/fgctl_hal_p2os.c (FGCTL_SRCS picks it
#                                  up; the libraries below are added here)
#   ./sim --world W --p2os ROBOT   host/simulator/sim_p2os.c, sim_cmd_p2os.c:
#                                  mk/sim.mk adds $(SIM_P2OS_SRCS) to SIM_MAIN_SRCS
#   build/fuzz/fuzz_p2os           make fuzz (clang, libFuzzer)
# (mk/p2os.mk is read after mk/lcm.mk and before mk/sim.mk.)

P2OS_CORE_SRCS := hal/p2os/p2os_packet.c hal/p2os/p2os_cmd.c hal/p2os/p2os_sip.c hal/p2os/p2os_io.c \
                  hal/p2os/p2os_eng_open.c hal/p2os/p2os_eng_run.c hal/p2os/p2os_eng_input.c
P2OS_SRCS := $(P2OS_CORE_SRCS) hal/p2os/hal_p2os.c
P2OS_HOST_LIB := $(BUILD)/host/libp2os.a
P2OS_SAN_LIB := $(BUILD)/san/libp2os.a
P2OS_WARN := -Wshadow -Wstrict-prototypes -Wmissing-prototypes

$(patsubst %.c,$(BUILD)/host/%.o,$(P2OS_SRCS)) $(patsubst %.c,$(BUILD)/san/%.o,$(P2OS_SRCS)): \
    CFLAGS_COMMON += $(P2OS_WARN)

$(P2OS_HOST_LIB): $(patsubst %.c,$(BUILD)/host/%.o,$(P2OS_SRCS))
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^
$(P2OS_SAN_LIB): $(patsubst %.c,$(BUILD)/san/%.o,$(P2OS_SRCS))
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^

# fgctl --hal p2os (--log and --pose-lcm are every backend's: mk/lcm.mk).
FGCTL_EXTRA_LIBS += $(P2OS_HOST_LIB)
$(BUILD)/bin/fgctl: $(P2OS_HOST_LIB)

# ./sim --p2os: the emulator and the packet code it shares with the backend,
# compiled into the sim binary.
SIM_P2OS_SRCS := host/simulator/sim_p2os.c host/simulator/sim_p2os_motion.c \
                 host/simulator/sim_p2os_cmdtab.c host/simulator/sim_cmd_p2os.c $(P2OS_CORE_SRCS)

# ---- tests (cmocka, sanitizers) ----
# test_p2os_packet: the codec against packets built by hand from the
#                   protocol description; test_p2os_sip: SIPs, odometry,
#                   models, motion arguments; test_p2os_engine: the protocol
#                   engine on a fake clock (no pty, no thread), the test its
#                   link and robot; test_p2os_conn: the backend
#                   against the emulator over a pty and TCP (a thread runs the
#                   emulator in real time), failures, the control loop;
P2OS_EMU_SAN_OBJS := $(BUILD)/san/host/simulator/sim_p2os.o $(BUILD)/san/host/simulator/sim_emu.o \
    $(BUILD)/san/host/simulator/sim_p2os_motion.o $(BUILD)/san/host/simulator/sim_p2os_cmdtab.o
P2OS_TEST_NAMES := test_p2os_packet test_p2os_sip test_p2os_engine test_p2os_conn
P2OS_TEST_BINS := $(patsubst %,$(BUILD)/tests/%,$(P2OS_TEST_NAMES))
# test_p2os_conn opens TCP ports: it runs in a network namespace of its own.
P2OS_TESTS := $(filter-out $(BUILD)/tests/test_p2os_conn,$(P2OS_TEST_BINS)) tests/e2e/p2os_conn.sh
tests/e2e/p2os_conn.sh: $(BUILD)/tests/test_p2os_conn

$(BUILD)/tests/test_p2os_packet $(BUILD)/tests/test_p2os_sip $(BUILD)/tests/test_p2os_engine: $(BUILD)/tests/%: \
    $(BUILD)/san/tests/unit/%.o $(P2OS_SAN_LIB) $(BUILD)/san/libhal.a $(FW_SAN_LIB) $(AW_SAN_LIB)
	@mkdir -p $(@D)
	$(CC) $(SAN) -o $@ $^ -lcmocka -lm

$(BUILD)/tests/test_p2os_conn: $(BUILD)/san/tests/unit/test_p2os_conn.o $(P2OS_EMU_SAN_OBJS) \
    $(P2OS_SAN_LIB) $(BUILD)/san/libctl.a $(DEFAULT_RULES_SAN_O) $(BUILD)/san/libsim.a \
    $(BUILD)/san/libhal.a $(BUILD)/san/librules.a $(FW_SAN_LIB) $(AW_SAN_LIB)
	@mkdir -p $(@D)
	$(CXX) $(SAN) -o $@ $^ -lcmocka -lbox2d -lpthread -lm

# test_p2os_motion: the emulator's motion controller on the simulation's
#                   clock (MOVE, HEAD, limits, motors off), the command
#                   table, the wheels' real motion against a wall.
P2OS_MOTION_TEST := $(BUILD)/tests/test_p2os_motion
$(P2OS_MOTION_TEST): $(BUILD)/san/tests/unit/test_p2os_motion.o \
    $(BUILD)/san/host/simulator/sim_p2os_motion.o $(BUILD)/san/host/simulator/sim_p2os_cmdtab.o \
    $(P2OS_SAN_LIB) $(BUILD)/san/libsim.a $(BUILD)/san/libhal.a $(FW_SAN_LIB) $(AW_SAN_LIB)
	@mkdir -p $(@D)
	$(CXX) $(SAN) -o $@ $^ -lcmocka -lbox2d -lm
P2OS_TESTS += $(P2OS_MOTION_TEST)
# test_p2os_emu: the emulator on a fake clock, the test its client on the pty.
$(BUILD)/tests/test_p2os_emu: $(BUILD)/san/tests/unit/test_p2os_emu.o $(P2OS_EMU_SAN_OBJS) \
    $(P2OS_SAN_LIB) $(BUILD)/san/libsim.a $(BUILD)/san/libhal.a $(FW_SAN_LIB) $(AW_SAN_LIB)
	@mkdir -p $(@D)
	$(CXX) $(SAN) -o $@ $^ -lcmocka -lbox2d -lpthread -lm
P2OS_TESTS += $(BUILD)/tests/test_p2os_emu

TESTS += $(P2OS_TESTS)

# End to end: ./sim --p2os and ./fgctl --hal p2os over a pty and TCP;
# p2os_aria.sh: an ARIA-like client (tests/e2e/p2os_probe.c) sends MOVE,
# HEAD, VEL while the motors are off, drives into a wall; p2os_models.sh:
# the subclasses MobileSim showed, an unknown one, a TCP reset right after
# accept (tests/e2e/p2os_fake.py plays those robots).
P2OS_PROBE := $(BUILD)/tests/p2os_probe
$(P2OS_PROBE): $(BUILD)/san/tests/e2e/p2os_probe.o $(P2OS_SAN_LIB) $(BUILD)/san/libhal.a $(AW_SAN_LIB)
	@mkdir -p $(@D)
	$(CC) $(SAN) -o $@ $^ -lm
P2OS_E2E := tests/e2e/p2os_drive.sh tests/e2e/p2os_fail.sh tests/e2e/p2os_cli.sh \
            tests/e2e/p2os_aria.sh tests/e2e/p2os_models.sh
$(P2OS_E2E): $(BUILD)/tests/test_svc $(P2OS_PROBE)
TESTS += $(P2OS_E2E)

.PHONY: p2os-test
p2os-test: $(P2OS_TESTS) sim fgctl
	@tools/run-tests $(P2OS_TESTS) $(P2OS_E2E)

# ---- the packet-parser fuzzer (make fuzz) ----
P2OS_FUZZ_CC ?= clang
P2OS_FUZZ_FLAGS := -std=c11 -g -O1 $(WARN) -I. -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE \
                   -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
P2OS_FUZZ_SRCS := hal/p2os/p2os_packet.c hal/p2os/p2os_cmd.c hal/p2os/p2os_sip.c hal/hal_robot.c \
                  tests/fuzz/fuzz_p2os.c
P2OS_FUZZ_OBJS := $(patsubst %.c,$(BUILD)/fuzz/p2os/%.o,$(P2OS_FUZZ_SRCS))
$(BUILD)/fuzz/p2os/%.o: %.c
	@mkdir -p $(@D)
	$(P2OS_FUZZ_CC) $(P2OS_FUZZ_FLAGS) -MMD -MP -c $< -o $@
$(BUILD)/fuzz/fuzz_p2os: $(P2OS_FUZZ_OBJS)
	@mkdir -p $(@D)
	$(P2OS_FUZZ_CC) -fsanitize=fuzzer,address,undefined $^ -o $@ -lm
FUZZERS += $(BUILD)/fuzz/fuzz_p2os
