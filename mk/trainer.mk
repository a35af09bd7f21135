# mk/trainer.mk: ./trainer (host/trainer): learning, evaluation, export.
TRAINER_SRCS := $(wildcard host/trainer/*.c)
TRAINER_LIB_SRCS := $(filter-out host/trainer/trainer_main.c,$(TRAINER_SRCS))
TRAINER_HOST_LIB := $(BUILD)/host/libtrainer.a
TRAINER_SAN_LIB := $(BUILD)/san/libtrainer.a
$(TRAINER_HOST_LIB): $(patsubst %.c,$(BUILD)/host/%.o,$(TRAINER_LIB_SRCS))
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^
$(TRAINER_SAN_LIB): $(patsubst %.c,$(BUILD)/san/%.o,$(TRAINER_LIB_SRCS))
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^

# The default rule file as text (fgctl_default_fcl, mk/core.mk): learning
# takes the bases it does not learn, and the variables, from it.
DEFAULT_FCL_HOST_O := $(BUILD)/host/$(DEFAULT_FCL_C:.c=.o)
DEFAULT_FCL_SAN_O := $(BUILD)/san/$(DEFAULT_FCL_C:.c=.o)
HAND_FCL_HOST_O := $(BUILD)/host/$(HAND_FCL_C:.c=.o)
HAND_FCL_SAN_O := $(BUILD)/san/$(HAND_FCL_C:.c=.o)

# The libraries every trainer binary links, in link order.
TRAINER_LINK_HOST = $(TRAINER_HOST_LIB) $(CTL_HOST_LIB) $(DEFAULT_RULES_HOST_O) $(DEFAULT_FCL_HOST_O) $(HAND_FCL_HOST_O) \
                    $(RENDER_HOST_LIB) $(SIM_HOST_LIB) $(HAL_HOST_LIB) $(RULES_HOST_LIB) $(FW_HOST_LIB) \
                    $(AW_HOST_LIB)
TRAINER_LINK_SAN = $(TRAINER_SAN_LIB) $(CTL_SAN_LIB) $(DEFAULT_RULES_SAN_O) $(DEFAULT_FCL_SAN_O) $(HAND_FCL_SAN_O) \
                   $(RENDER_SAN_LIB) $(SIM_SAN_LIB) $(HAL_SAN_LIB) $(RULES_SAN_LIB) $(FW_SAN_LIB) \
                   $(AW_SAN_LIB)
TRAINER_LDLIBS = $(SIM_LDLIBS) $(RENDER_LDLIBS) -lpthread -lm

$(BUILD)/bin/trainer: $(BUILD)/host/host/trainer/trainer_main.o $(TRAINER_LINK_HOST)
	@mkdir -p $(@D)
	$(CXX) -o $@ $^ $(TRAINER_LDLIBS)
trainer: $(BUILD)/bin/trainer
	cp $< $@.tmp && mv -f $@.tmp $@   # atomic: works while an old ./trainer runs
BINS += trainer

TESTS += tests/e2e/trainer_cli.sh tests/e2e/learned_rules.sh tests/e2e/suite_eval.sh \
         tests/e2e/guard.sh tests/e2e/revise_rules.sh tests/e2e/leave.sh
# The style's structure rules (tools/code-structure) in every folder of host C code: no
# function over 120 lines, no include or call cycle within a folder.
TESTS += tests/e2e/code_structure.sh

# ---- learning (host/trainer/learn*.c, docs/trainer.md) ----
# Unit tests (cmocka, sanitizers): the reward, start poses, determinism,
# resuming mid-episode, the controller file; the population file; the vote;
# the option tables every subcommand parses with (trainer_optab).
LEARN_TESTS := $(BUILD)/tests/test_learn $(BUILD)/tests/test_learn_pop $(BUILD)/tests/test_learn_vote \
               $(BUILD)/tests/test_optab
$(LEARN_TESTS): $(BUILD)/tests/%: $(BUILD)/san/tests/unit/%.o $(TRAINER_LINK_SAN)
	@mkdir -p $(@D)
	$(CXX) $(SAN) -o $@ $^ -lcmocka $(TRAINER_LDLIBS)
TESTS += $(LEARN_TESTS)

# End to end: ./trainer learning from the command line (short runs).
TESTS += tests/e2e/trainer_learn.sh

# ---- the Pittsburgh-style GA (host/trainer/pitt*.c, docs/pittsburgh.md) ----
PITT_TESTS := $(BUILD)/tests/test_pitt
$(PITT_TESTS): $(BUILD)/tests/%: $(BUILD)/san/tests/unit/%.o $(TRAINER_LINK_SAN)
	@mkdir -p $(@D)
	$(CXX) $(SAN) -o $@ $^ -lcmocka $(TRAINER_LDLIBS)
TESTS += $(PITT_TESTS) tests/e2e/trainer_pitt.sh

# Benchmark: simulated steps per second while learning.
LEARN_BENCH := $(BUILD)/bench/bench_learn
$(LEARN_BENCH): $(BUILD)/host/bench/bench_learn.o $(TRAINER_LINK_HOST)
	@mkdir -p $(@D)
	$(CXX) -o $@ $^ $(TRAINER_LDLIBS)
BENCHES += $(LEARN_BENCH)
# Issue 4's figures: the pipeline's wall time per base and its success (about 4 min).
BENCHES += bench/bench_pipeline.sh
# Issue 18's `make learned`: the controller learned from scratch as
# rules/learned.fcl was, the wall time per base, its figures on validation and
# on the test split (about 8 min; BENCH_LEARNED=0 skips it). `make learned`
# makes it as learned.fcl.
BENCHES += bench/bench_learned.sh
.PHONY: learned
learned: trainer
	tools/learn-controller -o learned.fcl

.PHONY: learn-test
learn-test: $(LEARN_TESTS) trainer
	@tools/run-tests $(LEARN_TESTS) tests/e2e/trainer_learn.sh

# ---- the population file reader's libFuzzer target (make fuzz) ----
# learn_pop.c and what it calls: the bases' defaults, the world specs it
# checks (world_gen, the suite families), the rules' helpers, the fixed-
# point and classifier-system cores. The world parser's and the FCL
# reader's fuzz objects are shared (mk/sim.mk, mk/rules.mk), their own
# targets and doubled firmware and atomic-writer objects left out.
TRAINER_FUZZ_SRCS := host/trainer/learn_pop.c host/trainer/learn_def.c host/trainer/learn_suite.c \
                     $(filter firmware/lcs/%,$(FW_SRCS)) tests/fuzz/fuzz_pop.c
TRAINER_FUZZ_OBJS := $(patsubst %.c,$(BUILD)/fuzz/trainer/%.o,$(TRAINER_FUZZ_SRCS)) \
                     $(filter-out %/fuzz_fcl.o,$(RULES_FUZZ_OBJS)) \
                     $(filter-out %/fuzz_world.o $(BUILD)/fuzz/sim/firmware/% $(BUILD)/fuzz/sim/host/io/%,$(SIM_FUZZ_OBJS))
$(BUILD)/fuzz/trainer/%.o: %.c
	@mkdir -p $(@D)
	clang -std=c11 -g -O1 $(WARN) -I. -I$(BUILD)/gen -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE \
	      -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -MMD -MP -c $< -o $@
$(BUILD)/fuzz/fuzz_pop: $(TRAINER_FUZZ_OBJS)
	clang -fsanitize=fuzzer,address,undefined $^ -o $@ -lm
FUZZERS += $(BUILD)/fuzz/fuzz_pop
