# mk/view.mk: ./sim view, the live browser viewer (host/view, vw_ prefix;
# docs/viewer.md).
#
#   build/host/libview.a   host/view/*.c and the page (host/view/page/,
#                          built in by tools/embed-text as vw_page_html, _js, _css)
#   ./sim view             host/view/vw_cmd.c (sim_cmd_view), linked into ./sim by
#                          mk/sim.mk before the server's and the simulator's libraries,
#                          with $(VIEW_LDLIBS)
#   tests: test_view (cmocka, sanitizers), tests/e2e/view_lockstep.sh (chromium)

VIEW_SRCS := $(wildcard host/view/*.c)
VIEW_PAGE_C := $(BUILD)/gen/view_page_html.c $(BUILD)/gen/view_page_js.c $(BUILD)/gen/view_page_css.c
GENERATED += $(VIEW_PAGE_C)
$(BUILD)/gen/view_page_html.c: host/view/page/index.html tools/embed-text
	@mkdir -p $(@D)
	tools/embed-text vw_page_html $< $@
$(BUILD)/gen/view_page_js.c: host/view/page/view.js tools/embed-text
	@mkdir -p $(@D)
	tools/embed-text vw_page_js $< $@
$(BUILD)/gen/view_page_css.c: host/view/page/view.css tools/embed-text
	@mkdir -p $(@D)
	tools/embed-text vw_page_css $< $@

VIEW_CFLAGS := $(shell pkg-config --cflags libmicrohttpd 2>/dev/null)
VIEW_LDLIBS := $(or $(shell pkg-config --libs libmicrohttpd 2>/dev/null),-lmicrohttpd) -lpthread
VIEW_OBJS_host := $(patsubst %.c,$(BUILD)/host/%.o,$(VIEW_SRCS))
VIEW_OBJS_san := $(patsubst %.c,$(BUILD)/san/%.o,$(VIEW_SRCS))
$(VIEW_OBJS_host) $(VIEW_OBJS_san): CFLAGS_COMMON += $(VIEW_CFLAGS) -Wshadow -Wstrict-prototypes -Wmissing-prototypes
$(VIEW_OBJS_host) $(VIEW_OBJS_san) $(BUILD)/san/tests/unit/test_view.o: | $(LCM_GEN_H)

VIEW_HOST_LIB := $(BUILD)/host/libview.a
VIEW_SAN_LIB := $(BUILD)/san/libview.a
$(VIEW_HOST_LIB): $(VIEW_OBJS_host) $(patsubst %.c,$(BUILD)/host/%.o,$(VIEW_PAGE_C))
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^
$(VIEW_SAN_LIB): $(VIEW_OBJS_san) $(patsubst %.c,$(BUILD)/san/%.o,$(VIEW_PAGE_C))
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^

# ---- tests ----
# The model (messages in, JSON out), the log reader and player, the HTTP side
# on a port of a private network namespace is left to the end-to-end test.
$(BUILD)/tests/test_view: $(BUILD)/san/tests/unit/test_view.o $(VIEW_SAN_LIB) $(HALSIM_SAN_LIB) \
                          $(LCMTYPES_SAN_LIB) $(BUILD)/san/librender.a $(BUILD)/san/libsim.a \
                          $(BUILD)/san/libhal.a $(FW_SAN_LIB) $(AW_SAN_LIB)
	@mkdir -p $(@D)
	$(CXX) $(SAN) -o $@ $^ -lcmocka $(VIEW_LDLIBS) $(LCM_LDLIBS) $(RENDER_LDLIBS) $(SIM_LDLIBS)
TESTS += $(BUILD)/tests/test_view

# End to end: sim serve --lockstep, two fgctl clients, sim view, headless chromium.
VIEW_E2E := tests/e2e/view_lockstep.sh
TESTS += $(VIEW_E2E)
BENCHES += bench/bench_view.sh

# The viewer's model on every message it may hear: a libFuzzer target (make
# fuzz), with the LCM client's and the world parser's objects (mk/sim.mk).
VIEW_FUZZ_OBJS := $(patsubst %.c,$(BUILD)/fuzz/lcm/%.o,$(LCM_FUZZ_COMMON) hal/sim/hal_sim.c \
                  host/view/vw_model.c host/view/vw_json.c host/view/vw_buf.c tests/fuzz/fuzz_view.c)
$(BUILD)/fuzz/fuzz_view: $(VIEW_FUZZ_OBJS) $(LCM_FUZZ_WORLD_OBJS)
	clang -fsanitize=fuzzer,address,undefined $^ -o $@ $(LCM_LDLIBS) -lm
FUZZERS += $(BUILD)/fuzz/fuzz_view
