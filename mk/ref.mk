# mk/ref.mk: the independent reference (fuzzylite 6.0 behind the C
# interface tests/ref/fl_ref.h), the tests that use it, the fz property
# test, and the fz_eval / nav_step benchmark.
#
#   build/tests/test_vs_fuzzylite  fz_eval against fuzzylite on every block of
#                                  rules/expert.fcl, tests/data/fcl/*.fcl and
#                                  hand-built engines (sanitizers on our C code
#                                  and on fl_ref.cpp; libfuzzylite itself is not
#                                  instrumented)
#   build/tests/test_fz_random     range/default properties over random inputs
#   build/bench/bench_fz           -O2, no sanitizers
#
# fuzzylite is C++, so whatever contains fl_ref.o is linked with $(CXX).
# librules.a is named by path: mk/rules.mk is read after this file.

REF_FL_LIBS := -lfuzzylite
REF_RULES_SAN_LIB := $(BUILD)/san/librules.a $(AW_SAN_LIB)
REF_RULES_HOST_LIB := $(BUILD)/host/librules.a $(AW_HOST_LIB)

$(BUILD)/tests/test_vs_fuzzylite: $(BUILD)/san/tests/unit/test_vs_fuzzylite.o \
    $(BUILD)/san/tests/ref/fl_ref.o $(REF_RULES_SAN_LIB) $(FW_SAN_LIB)
	@mkdir -p $(@D)
	$(CXX) $(SAN) -o $@ $^ $(REF_FL_LIBS) -lcmocka -lm

$(BUILD)/tests/test_fz_random: $(BUILD)/san/tests/unit/test_fz_random.o \
    $(REF_RULES_SAN_LIB) $(FW_SAN_LIB)
	@mkdir -p $(@D)
	$(CC) $(SAN) -o $@ $^ -lcmocka -lm

$(BUILD)/tests/test_fz_grid: $(BUILD)/san/tests/unit/test_fz_grid.o \
    $(REF_RULES_SAN_LIB) $(FW_SAN_LIB)
	@mkdir -p $(@D)
	$(CC) $(SAN) -o $@ $^ -lcmocka -lm

# nav_step runs the compiled default tables (build/gen/default_rules.c from
# rules/expert.fcl by fclc, see mk/core.mk).
$(BUILD)/bench/bench_fz: $(BUILD)/host/bench/bench_fz.o $(BUILD)/host/tests/ref/fl_ref.o \
    $(DEFAULT_RULES_HOST_O) $(REF_RULES_HOST_LIB) $(FW_HOST_LIB) $(AW_HOST_LIB)
	@mkdir -p $(@D)
	$(CXX) -o $@ $^ $(REF_FL_LIBS) -lm

TESTS += $(BUILD)/tests/test_fz_random $(BUILD)/tests/test_fz_grid $(BUILD)/tests/test_vs_fuzzylite
BENCHES += $(BUILD)/bench/bench_fz

.PHONY: ref-test
ref-test: $(BUILD)/tests/test_fz_random $(BUILD)/tests/test_vs_fuzzylite
	@tools/run-tests $^
