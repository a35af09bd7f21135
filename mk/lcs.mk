# mk/lcs.mk: the classifier system's unit tests (firmware/lcs, docs/lcs.md).
# The core itself is in libfgfw.a already (FW_SRCS takes firmware/lcs/*.c).
#
#   make lcs-test   just these tests (make test runs them with the rest)

# tests/unit/test_<name>.c for each name below, built with the sanitizers
# against the firmware core and the default (expert) rule tables, which
# several tests use as the controller's shape and as a seed rule base.
LCS_TESTS := lcs_rng lcs_code lcs_credit lcs_ga lcs_learn lcs_reward
LCS_TEST_BINS := $(patsubst %,$(BUILD)/tests/test_%,$(LCS_TESTS))
TESTS += $(LCS_TEST_BINS)

$(LCS_TEST_BINS): $(BUILD)/tests/test_%: $(BUILD)/san/tests/unit/test_%.o $(DEFAULT_RULES_SAN_O) $(FW_SAN_LIB)
	@mkdir -p $(@D)
	$(CC) $(SAN) -o $@ $^ -lcmocka -lm

# The learned tables through the host's FCL writer and reader: needs the
# rule library too (named by path: mk/rules.mk comes after this file).
LCS_FCL_TEST := $(BUILD)/tests/test_lcs_fcl
$(LCS_FCL_TEST): $(BUILD)/san/tests/unit/test_lcs_fcl.o $(BUILD)/san/librules.a $(FW_SAN_LIB) $(AW_SAN_LIB)
	@mkdir -p $(@D)
	$(CC) $(SAN) -o $@ $^ -lcmocka -lm
TESTS += $(LCS_FCL_TEST)

.PHONY: lcs-test
lcs-test: $(LCS_TEST_BINS) $(LCS_FCL_TEST)
	@tools/run-tests $(LCS_TEST_BINS) $(LCS_FCL_TEST)
