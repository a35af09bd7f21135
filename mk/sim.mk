# mk/sim.mk: the HAL helpers, the simulator core and ./sim.
#
#   build/host/libhal.a  build/san/libhal.a   hal/hal_robot.c, hal/hal_nav.c
#   build/host/libsim.a  build/san/libsim.a   the world, physics (Box2D),
#                                             sensors, pose, sim_t, sim_hal
#   ./sim                                     the command line (a copy of
#                                             build/host/host/simulator/sim)
#
# Programs linking the simulator (trainer, fgctl, later sim subcommands):
#   $(SIM_HOST_LIB) $(HAL_HOST_LIB) $(FW_HOST_LIB) $(SIM_LDLIBS), linked with $(CXX).
# New simulator library sources (LCM server, rendering, paths) go into
# SIM_LIB_SRCS below; new ./sim subcommand files into SIM_MAIN_SRCS.

HAL_SRCS := hal/hal_robot.c hal/hal_nav.c
HAL_HOST_LIB := $(BUILD)/host/libhal.a
HAL_SAN_LIB := $(BUILD)/san/libhal.a

SIM_LIB_SRCS := \
	host/simulator/geom.c \
	host/simulator/sim_rng.c \
	host/simulator/sim_params.c \
	host/simulator/world.c \
	host/simulator/world_parse.c \
	host/simulator/world_parse_robot.c \
	host/simulator/world_parse_util.c \
	host/simulator/world_check.c \
	host/simulator/world_write.c \
	host/simulator/worlds_builtin.c \
	host/simulator/gen_util.c \
	host/simulator/world_gen.c \
	host/simulator/world_gen_spec.c \
	host/simulator/clearance.c \
	host/simulator/cone_geom.c \
	host/simulator/suite.c \
	host/simulator/suite_def.c \
	host/simulator/suite_rooms.c \
	host/simulator/suite_fields.c \
	host/simulator/suite_multi.c \
	host/simulator/sim_physics.cpp \
	host/simulator/sensors.c \
	host/simulator/sim_pose.c \
	host/simulator/sim.c \
	host/simulator/sim_hal.c \
	host/simulator/sim_demo.c
SIM_MAIN_SRCS := \
	host/simulator/sim_main.c \
	host/simulator/sim_opt.c \
	host/simulator/sim_cmd_world.c \
	host/simulator/sim_cmd_run.c \
	host/simulator/sim_cmd_serve.c \
	host/simulator/sim_cmd_png.c
# the robot emulators (--p2os, --labmate) and their shared pty and loop
SIM_MAIN_SRCS += host/simulator/sim_emu.c
SIM_MAIN_SRCS += $(SIM_P2OS_SRCS)
SIM_MAIN_SRCS += $(LABMATE_SIM_SRCS)

SIM_HOST_LIB := $(BUILD)/host/libsim.a
SIM_SAN_LIB := $(BUILD)/san/libsim.a
SIM_LDLIBS := -lbox2d -lm

sim_objs = $(patsubst %.cpp,$(1)/%.o,$(patsubst %.c,$(1)/%.o,$(2)))

$(HAL_HOST_LIB): $(call sim_objs,$(BUILD)/host,$(HAL_SRCS))
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^
$(HAL_SAN_LIB): $(call sim_objs,$(BUILD)/san,$(HAL_SRCS))
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^
$(SIM_HOST_LIB): $(call sim_objs,$(BUILD)/host,$(SIM_LIB_SRCS))
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^
$(SIM_SAN_LIB): $(call sim_objs,$(BUILD)/san,$(SIM_LIB_SRCS))
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^

SIM_BIN := $(BUILD)/host/host/simulator/sim
# The viewer's library (mk/view.mk, read after this file: its path spelled out)
# comes first: it uses the server's, the client's and the simulator's.
SIM_VIEW_LIB := $(BUILD)/host/libview.a
$(SIM_BIN): $(call sim_objs,$(BUILD)/host,$(SIM_MAIN_SRCS)) $(SIM_VIEW_LIB) $(SIM_SERVE_LIBS) $(RENDER_HOST_LIB) \
            $(SIM_HOST_LIB) $(HAL_HOST_LIB) $(AW_HOST_LIB)
	@mkdir -p $(@D)
	$(CXX) -o $@ $^ $(SIM_LDLIBS) $(SIM_SERVE_LDLIBS) $(RENDER_LDLIBS) $(VIEW_LDLIBS)
sim: $(SIM_BIN)
	cp $< $@.tmp && mv -f $@.tmp $@   # atomic: works while an old ./sim runs
BINS += sim

# ---- tests (cmocka, sanitizers; test_sim_cli runs ./sim, which make test builds) ----
SIM_TESTS := test_world test_sensors test_sim test_sim_hal test_sim_cli
SIM_TEST_BINS := $(addprefix $(BUILD)/tests/,$(SIM_TESTS))
$(SIM_TEST_BINS): $(BUILD)/tests/%: $(BUILD)/san/tests/unit/%.o $(SIM_SAN_LIB) $(HAL_SAN_LIB) $(AW_SAN_LIB)
	@mkdir -p $(@D)
	$(CXX) $(SAN) -o $@ $^ -lcmocka $(SIM_LDLIBS)
TESTS += $(SIM_TEST_BINS)

# ---- benchmark ----
SIM_BENCH := $(BUILD)/host/bench/bench_sim
$(SIM_BENCH): $(BUILD)/host/bench/bench_sim.o $(SIM_HOST_LIB) $(HAL_HOST_LIB) $(AW_HOST_LIB)
	@mkdir -p $(@D)
	$(CXX) -o $@ $^ $(SIM_LDLIBS)
BENCHES += $(SIM_BENCH)

# ---- the world parser's libFuzzer target (make fuzz) ----
SIM_FUZZ_SRCS := hal/hal_robot.c hal/hal_nav.c $(filter-out %.cpp,$(filter host/simulator/world% host/simulator/geom.c host/simulator/sim_params.c \
                   host/simulator/gen_util.c host/simulator/suite%,$(SIM_LIB_SRCS))) \
                 $(filter firmware/fixed/%,$(FW_SRCS)) $(AW_SRCS) tests/fuzz/fuzz_world.c
SIM_FUZZ_OBJS := $(patsubst %.c,$(BUILD)/fuzz/sim/%.o,$(SIM_FUZZ_SRCS))
$(BUILD)/fuzz/sim/%.o: %.c
	@mkdir -p $(@D)
	clang -std=c11 -g -O1 $(WARN) -I. -I$(BUILD)/gen -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE \
	      -fsanitize=fuzzer-no-link,address,undefined -c $< -o $@
$(BUILD)/fuzz/fuzz_world: $(SIM_FUZZ_OBJS)
	clang -fsanitize=fuzzer,address,undefined $^ -o $@ -lm
FUZZERS += $(BUILD)/fuzz/fuzz_world

# ---- the LCM messages each side decodes: libFuzzer targets (make fuzz) ----
# The generated types and lcm/fgctl_wire.c, the server's checks
# (sim_serve_msg.c) or the client (hal/sim/hal_sim.c), the conversions
# (lcm/fgctl_msg.c), and
# the world parser's objects above for the run's world. -llcm only for the
# generated publish and subscribe functions the targets never call.
LCM_FUZZ_COMMON := $(LCM_GEN_C) lcm/fgctl_wire.c lcm/fgctl_msg.c
LCM_FUZZ_WORLD_OBJS := $(filter-out %/fuzz_world.o,$(SIM_FUZZ_OBJS))
LCM_FUZZ_SERVER_OBJS := $(patsubst %.c,$(BUILD)/fuzz/lcm/%.o,$(LCM_FUZZ_COMMON) \
                        host/simulator/sim_serve_msg.c tests/fuzz/fuzz_lcm_server.c)
LCM_FUZZ_CLIENT_OBJS := $(patsubst %.c,$(BUILD)/fuzz/lcm/%.o,$(LCM_FUZZ_COMMON) \
                        hal/sim/hal_sim.c tests/fuzz/fuzz_lcm_client.c)
$(BUILD)/fuzz/lcm/%.o: %.c | $(LCM_GEN_H)
	@mkdir -p $(@D)
	clang -std=c11 -g -O1 $(WARN) -Wno-unused-parameter -I. -I$(BUILD)/gen -D_POSIX_C_SOURCE=200809L \
	      -D_DEFAULT_SOURCE -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all \
	      -MMD -MP -c $< -o $@
$(BUILD)/fuzz/fuzz_lcm_server: $(LCM_FUZZ_SERVER_OBJS) $(LCM_FUZZ_WORLD_OBJS)
	clang -fsanitize=fuzzer,address,undefined $^ -o $@ $(LCM_LDLIBS) -lm
$(BUILD)/fuzz/fuzz_lcm_client: $(LCM_FUZZ_CLIENT_OBJS) $(LCM_FUZZ_WORLD_OBJS)
	clang -fsanitize=fuzzer,address,undefined $^ -o $@ $(LCM_LDLIBS) -lm
FUZZERS += $(BUILD)/fuzz/fuzz_lcm_server $(BUILD)/fuzz/fuzz_lcm_client
