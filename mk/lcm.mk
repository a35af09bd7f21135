# mk/lcm.mk: the LCM messages (lcm/*.lcm, package fgctl), the environment
# server (./sim serve) and the LCM robot client (hal/sim). Protocol:
# docs/protocol-lcm.md.
#
#   build/gen/lcmtypes/fgctl_<name>_t.{c,h}  lcm-gen -c of lcm/<name>_t.lcm
#   build/{host,san}/liblcmtypes.a         the generated C types, their safe decoders
#                                          (fgctl_wire.c) and conversions (fgctl_msg.c)
#   build/{host,san}/libhalsim.a           hal/sim/hal_sim.c: the client backend
#   build/{host,san}/libhalsvc.a           hal/svc: --log and --pose-lcm for every backend
#   build/{host,san}/libsimserve.a         host/simulator/sim_serve.c: the server
#   ./sim serve                            host/simulator/sim_cmd_serve.c, linked by
#                                          mk/sim.mk with $(SIM_SERVE_LIBS) $(SIM_SERVE_LDLIBS)
#   fgctl --hal sim                        app/fgctl/fgctl_hal_sim.c (fgctl_backend_sim),
#                                          through FGCTL_EXTRA_LIBS / FGCTL_EXTRA_LDLIBS
# (mk/lcm.mk is read before mk/sim.mk: paths of sim.mk's libraries are
# spelled out here, not taken from its variables.)

LCM_DEFS := $(sort $(wildcard lcm/*.lcm))
LCM_GEN_DIR := $(BUILD)/gen/lcmtypes
LCM_GEN_C := $(patsubst lcm/%.lcm,$(LCM_GEN_DIR)/fgctl_%.c,$(LCM_DEFS))
LCM_GEN_H := $(LCM_GEN_C:.c=.h)
GENERATED += $(LCM_GEN_C) $(LCM_GEN_H)
LCM_LDLIBS := -llcm

# One lcm-gen run per file makes its .c and .h (a grouped pattern rule).
$(LCM_GEN_DIR)/fgctl_%.c $(LCM_GEN_DIR)/fgctl_%.h: lcm/%.lcm
	@mkdir -p $(@D)
	lcm-gen -c --c-cpath $(LCM_GEN_DIR) --c-hpath $(LCM_GEN_DIR) --cinclude lcmtypes $<

LCM_HOST_OBJS := $(patsubst %.c,$(BUILD)/host/%.o,$(LCM_GEN_C))
LCM_SAN_OBJS := $(patsubst %.c,$(BUILD)/san/%.o,$(LCM_GEN_C))
# lcm-gen's code has unused parameters.
$(LCM_HOST_OBJS) $(LCM_SAN_OBJS): CFLAGS_COMMON += -Wno-unused-parameter
$(LCM_HOST_OBJS) $(LCM_SAN_OBJS): | $(LCM_GEN_H)

# With them, lcm/fgctl_wire.c: every receiver decodes through it (the
# generated decoder trusts the bytes); and lcm/fgctl_msg.c, the one place
# HAL structures become messages and back (the client, the server, the run
# log and the external pose; it needs libhal after it).
LCMTYPES_HOST_LIB := $(BUILD)/host/liblcmtypes.a
LCMTYPES_SAN_LIB := $(BUILD)/san/liblcmtypes.a
$(LCMTYPES_HOST_LIB): $(LCM_HOST_OBJS) $(BUILD)/host/lcm/fgctl_wire.o $(BUILD)/host/lcm/fgctl_msg.o
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^
$(LCMTYPES_SAN_LIB): $(LCM_SAN_OBJS) $(BUILD)/san/lcm/fgctl_wire.o $(BUILD)/san/lcm/fgctl_msg.o
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^

# Sources that include the generated headers.
LCM_USERS := hal/sim/hal_sim.c host/simulator/sim_serve.c host/simulator/sim_serve_msg.c lcm/fgctl_wire.c \
             lcm/fgctl_msg.c \
             app/fgctl/fgctl_publish.c \
             $(wildcard tests/unit/test_lcm_*.c)
$(patsubst %.c,$(BUILD)/host/%.o,$(LCM_USERS)) $(patsubst %.c,$(BUILD)/san/%.o,$(LCM_USERS)): | $(LCM_GEN_H)

HALSIM_HOST_LIB := $(BUILD)/host/libhalsim.a
HALSIM_SAN_LIB := $(BUILD)/san/libhalsim.a
$(HALSIM_HOST_LIB): $(BUILD)/host/hal/sim/hal_sim.o
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^
$(HALSIM_SAN_LIB): $(BUILD)/san/hal/sim/hal_sim.o
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^

# hal/svc: the run log and the external pose every backend has (fgctl --log,
# --pose-lcm), as a backend wrapping another (svc_hal.h).
HALSVC_SRCS := hal/svc/svc_log.c hal/svc/svc_pose.c hal/svc/svc_hal.c
HALSVC_HOST_LIB := $(BUILD)/host/libhalsvc.a
HALSVC_SAN_LIB := $(BUILD)/san/libhalsvc.a
$(patsubst %.c,$(BUILD)/host/%.o,$(HALSVC_SRCS)) $(patsubst %.c,$(BUILD)/san/%.o,$(HALSVC_SRCS)): \
    CFLAGS_COMMON += -Wshadow -Wstrict-prototypes -Wmissing-prototypes
$(patsubst %.c,$(BUILD)/host/%.o,$(HALSVC_SRCS) tests/unit/test_svc.c) \
$(patsubst %.c,$(BUILD)/san/%.o,$(HALSVC_SRCS) tests/unit/test_svc.c): | $(LCM_GEN_H)
$(HALSVC_HOST_LIB): $(patsubst %.c,$(BUILD)/host/%.o,$(HALSVC_SRCS))
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^
$(HALSVC_SAN_LIB): $(patsubst %.c,$(BUILD)/san/%.o,$(HALSVC_SRCS))
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^

SIMSERVE_HOST_LIB := $(BUILD)/host/libsimserve.a
SIMSERVE_SAN_LIB := $(BUILD)/san/libsimserve.a
$(SIMSERVE_HOST_LIB): $(BUILD)/host/host/simulator/sim_serve.o $(BUILD)/host/host/simulator/sim_serve_msg.o
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^
$(SIMSERVE_SAN_LIB): $(BUILD)/san/host/simulator/sim_serve.o $(BUILD)/san/host/simulator/sim_serve_msg.o
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^

# For ./sim (mk/sim.mk puts these before libsim.a and libhal.a).
SIM_SERVE_LIBS := $(SIMSERVE_HOST_LIB) $(LCMTYPES_HOST_LIB)
SIM_SERVE_LDLIBS := $(LCM_LDLIBS)

# fgctl: the services around every backend, and --hal sim.
FGCTL_EXTRA_LIBS += $(HALSVC_HOST_LIB) $(HALSIM_HOST_LIB) $(LCMTYPES_HOST_LIB)
FGCTL_EXTRA_LDLIBS += $(LCM_LDLIBS)
$(BUILD)/bin/fgctl: $(HALSVC_HOST_LIB) $(HALSIM_HOST_LIB) $(LCMTYPES_HOST_LIB)

# ---- tests (cmocka, sanitizers) ----
# The libraries of the server and the client, then sim.mk's, the control
# loop's and the core's (for the fuzzy controller over memq).
LCM_TEST_LIBS := $(SIMSERVE_SAN_LIB) $(HALSIM_SAN_LIB) $(LCMTYPES_SAN_LIB) \
                 $(BUILD)/san/libctl.a $(BUILD)/san/libsim.a $(BUILD)/san/libhal.a \
                 $(BUILD)/san/librules.a $(DEFAULT_RULES_SAN_O) $(FW_SAN_LIB) $(AW_SAN_LIB)
LCM_TESTS := test_lcm_msg test_lcm_session test_lcm_lockstep test_lcm_realtime
LCM_TEST_BINS := $(addprefix $(BUILD)/san/tests/unit/,$(LCM_TESTS))
$(LCM_TEST_BINS): $(BUILD)/san/tests/unit/%: $(BUILD)/san/tests/unit/%.o $(LCM_TEST_LIBS)
	@mkdir -p $(@D)
	$(CXX) $(SAN) -o $@ $^ -lcmocka $(SIM_LDLIBS) $(LCM_LDLIBS)
TESTS += $(LCM_TEST_BINS)

# test_svc: the run log and the pose input (memq); with arguments the log
# reader and the localiser of the e2e scripts (p2os_drive.sh,
# labmate_drive.sh, sim_lcm_svc.sh).
$(BUILD)/tests/test_svc: $(BUILD)/san/tests/unit/test_svc.o $(HALSVC_SAN_LIB) $(LCMTYPES_SAN_LIB) \
    $(BUILD)/san/libhal.a $(FW_SAN_LIB) $(AW_SAN_LIB)
	@mkdir -p $(@D)
	$(CC) $(SAN) -o $@ $^ -lcmocka $(LCM_LDLIBS) -lm
TESTS += $(BUILD)/tests/test_svc

# A robot client for the end-to-end tests and the benchmark: it answers
# frames with a fixed command as fast as they come, or stops answering.
LCM_CLIENT := $(BUILD)/host/tests/lcm_client
$(LCM_CLIENT): $(BUILD)/host/tests/unit/test_lcm_client.o $(HALSIM_HOST_LIB) $(LCMTYPES_HOST_LIB) \
               $(BUILD)/host/libhal.a $(FW_HOST_LIB) $(AW_HOST_LIB)
	@mkdir -p $(@D)
	$(CC) -o $@ $^ $(LCM_LDLIBS) -lm

# End to end, inside a private network namespace (unshare -n) over udpm.
LCM_E2E := tests/e2e/sim_lcm_cli.sh tests/e2e/sim_lcm_open.sh tests/e2e/sim_lcm_crossing.sh \
           tests/e2e/sim_lcm_svc.sh
$(LCM_E2E): $(LCM_CLIENT) $(BUILD)/tests/test_svc
TESTS += $(LCM_E2E)

# ---- benchmark: frames/s over memq (in-process) and udpm (a namespace) ----
LCM_BENCH := $(BUILD)/host/tests/lcm_bench
$(LCM_BENCH): $(BUILD)/host/tests/unit/test_lcm_bench.o $(SIMSERVE_HOST_LIB) $(HALSIM_HOST_LIB) \
              $(LCMTYPES_HOST_LIB) $(BUILD)/host/libsim.a $(BUILD)/host/libhal.a $(FW_HOST_LIB) $(AW_HOST_LIB)
	@mkdir -p $(@D)
	$(CXX) -o $@ $^ $(SIM_LDLIBS) $(LCM_LDLIBS)
tests/e2e/sim_lcm_bench.sh: $(LCM_BENCH) $(LCM_CLIENT)
BENCHES += tests/e2e/sim_lcm_bench.sh

# ---- lcm-spy: the types for Java (make lcm-java; needs javac and
# liblcm-java's /usr/share/java/lcm.jar). Then
#   CLASSPATH=build/lcm/fgctl_lcmtypes.jar lcm-spy --lcm-url=URL
LCM_JAR := $(BUILD)/lcm/fgctl_lcmtypes.jar
LCM_JAVA_CP ?= /usr/share/java/lcm.jar
.PHONY: lcm-java
lcm-java: $(LCM_JAR)
$(LCM_JAR): $(LCM_DEFS)
	@test -f $(LCM_JAVA_CP) || { echo "lcm-java: $(LCM_JAVA_CP) is missing (apt-get install liblcm-java)"; exit 1; }
	rm -rf $(BUILD)/lcm/java && mkdir -p $(BUILD)/lcm/java/classes
	lcm-gen -j --jpath $(BUILD)/lcm/java $(LCM_DEFS)
	javac -cp $(LCM_JAVA_CP) -d $(BUILD)/lcm/java/classes $(BUILD)/lcm/java/fgctl/*.java
	jar cf $@ -C $(BUILD)/lcm/java/classes .

# ---- the LCM fuzz targets' seeds (mk/sim.mk builds the targets) ----
# `make lcm-fuzz-seeds` records them afresh: a lockstep run over memq://
# (tests/fuzz/lcm_seeds.c), every message as it went over the wire.
LCM_SEEDS := $(BUILD)/host/tests/lcm_seeds
$(LCM_SEEDS): $(BUILD)/host/tests/fuzz/lcm_seeds.o $(SIMSERVE_HOST_LIB) $(HALSIM_HOST_LIB) \
              $(LCMTYPES_HOST_LIB) $(BUILD)/host/libsim.a $(BUILD)/host/libhal.a $(FW_HOST_LIB) $(AW_HOST_LIB)
	@mkdir -p $(@D)
	$(CXX) -o $@ $^ $(SIM_LDLIBS) $(LCM_LDLIBS)
$(BUILD)/host/tests/fuzz/lcm_seeds.o: | $(LCM_GEN_H)
.PHONY: lcm-fuzz-seeds
lcm-fuzz-seeds: $(LCM_SEEDS)
	rm -rf tests/fuzz/corpus/fuzz_lcm_server tests/fuzz/corpus/fuzz_lcm_client
	mkdir -p tests/fuzz/corpus/fuzz_lcm_server tests/fuzz/corpus/fuzz_lcm_client
	$(LCM_SEEDS) tests/fuzz/corpus/fuzz_lcm_server tests/fuzz/corpus/fuzz_lcm_client

# What fgctl publishes for the live view (app/fgctl/fgctl_publish.c), over memq.
$(BUILD)/san/tests/unit/test_fgctl_publish.o: | $(LCM_GEN_H)
$(BUILD)/tests/test_fgctl_publish: $(BUILD)/san/tests/unit/test_fgctl_publish.o \
    $(BUILD)/san/app/fgctl/fgctl_publish.o $(BUILD)/san/libctl.a $(HALSIM_SAN_LIB) $(LCMTYPES_SAN_LIB) \
    $(BUILD)/san/libhal.a $(BUILD)/san/librules.a $(DEFAULT_RULES_SAN_O) $(BUILD)/san/$(BUILD)/gen/default_fcl.o \
    $(FW_SAN_LIB) $(AW_SAN_LIB)
	@mkdir -p $(@D)
	$(CC) $(SAN) -o $@ $^ -lcmocka $(LCM_LDLIBS) -lm
TESTS += $(BUILD)/tests/test_fgctl_publish
