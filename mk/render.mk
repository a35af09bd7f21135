# mk/render.mk: pictures (cairo PNG) and shortest paths.
#
#   build/host/librender.a  build/san/librender.a
#       host/simulator/render.c  drawing worlds and runs, the ./sim run hook
#       host/simulator/path.c    shortest paths of a disc robot
#   tests: test_render, test_path, test_world_gen, test_suite (cmocka, sanitizers)
#
# Programs using it link $(RENDER_HOST_LIB) before libsim.a and libhal.a
# and add $(RENDER_LDLIBS). ./sim does (mk/sim.mk), with its png subcommand
# host/simulator/sim_cmd_png.c in SIM_MAIN_SRCS. This fragment is read
# before mk/sim.mk, so prerequisites below name libsim/libhal by path.

# cairo draws; libpng (a dependency of libcairo2-dev) writes the PNGs faster
# than cairo's own writer.
CAIRO_CFLAGS := $(shell pkg-config --cflags cairo libpng 2>/dev/null)
CAIRO_LIBS := $(or $(shell pkg-config --libs cairo libpng 2>/dev/null),-lcairo -lpng16)

RENDER_SRCS := host/simulator/render.c host/simulator/path.c
RENDER_HOST_LIB := $(BUILD)/host/librender.a
RENDER_SAN_LIB := $(BUILD)/san/librender.a
RENDER_LDLIBS := $(CAIRO_LIBS) -lm

# Only the files that include cairo.h need its flags.
RENDER_CAIRO_OBJS := $(foreach t,host san,$(BUILD)/$(t)/host/simulator/render.o \
                       $(BUILD)/$(t)/tests/unit/test_render.o)
$(RENDER_CAIRO_OBJS): CFLAGS_COMMON += $(CAIRO_CFLAGS)

$(RENDER_HOST_LIB): $(patsubst %.c,$(BUILD)/host/%.o,$(RENDER_SRCS))
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^
$(RENDER_SAN_LIB): $(patsubst %.c,$(BUILD)/san/%.o,$(RENDER_SRCS))
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^

# ---- tests (cmocka, sanitizers) ----
# test_render also runs ./sim png's command function (with sim_cmd_world.o
# for sim_load_world_arg, sim_opt.o for its option errors).
RENDER_TEST_LIBS := $(RENDER_SAN_LIB) $(BUILD)/san/libsim.a $(BUILD)/san/libhal.a $(AW_SAN_LIB)
$(BUILD)/tests/test_path: $(BUILD)/san/tests/unit/test_path.o $(RENDER_TEST_LIBS)
	@mkdir -p $(@D)
	$(CXX) $(SAN) -o $@ $^ -lcmocka $(RENDER_LDLIBS) $(SIM_LDLIBS)
$(BUILD)/tests/test_render: $(BUILD)/san/tests/unit/test_render.o \
                            $(BUILD)/san/host/simulator/sim_cmd_png.o \
                            $(BUILD)/san/host/simulator/sim_cmd_world.o \
                            $(BUILD)/san/host/simulator/sim_opt.o $(RENDER_TEST_LIBS)
	@mkdir -p $(@D)
	$(CXX) $(SAN) -o $@ $^ -lcmocka $(RENDER_LDLIBS) $(SIM_LDLIBS)
# test_world_gen checks generated worlds (libsim) with the path search.
$(BUILD)/tests/test_world_gen: $(BUILD)/san/tests/unit/test_world_gen.o $(RENDER_TEST_LIBS)
	@mkdir -p $(@D)
	$(CXX) $(SAN) -o $@ $^ -lcmocka $(RENDER_LDLIBS) $(SIM_LDLIBS)
$(BUILD)/tests/test_clearance: $(BUILD)/san/tests/unit/test_clearance.o $(RENDER_TEST_LIBS)
	@mkdir -p $(@D)
	$(CXX) $(SAN) -o $@ $^ -lcmocka $(RENDER_LDLIBS) $(SIM_LDLIBS)
# test_suite checks the benchmark suite's worlds the same way.
$(BUILD)/tests/test_suite: $(BUILD)/san/tests/unit/test_suite.o $(RENDER_TEST_LIBS)
	@mkdir -p $(@D)
	$(CXX) $(SAN) -o $@ $^ -lcmocka $(RENDER_LDLIBS) $(SIM_LDLIBS)
TESTS += $(BUILD)/tests/test_render $(BUILD)/tests/test_path $(BUILD)/tests/test_world_gen \
         $(BUILD)/tests/test_suite $(BUILD)/tests/test_clearance
