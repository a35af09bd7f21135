# mk/experiments.mk: the experiments (docs/experiments.md) and their figures.
#
#   build/bin/fgplot       line plots and bar charts as PNG (host/plot, cairo)
#   make experiments       every experiment, fixed seeds, two processes at a
#                          time; writes docs/results.md and docs/results/*.png
#   tests/e2e/experiments_smoke.sh   one seed, short runs, into a temp dir
#
# EXPERIMENTS_ARGS passes options to tools/experiments (e.g. --seeds 40).

PLOT_BIN := $(BUILD)/bin/fgplot
$(BUILD)/host/host/plot/plot.o: CFLAGS_COMMON += $(CAIRO_CFLAGS)
$(PLOT_BIN): $(BUILD)/host/host/plot/plot.o $(AW_HOST_LIB)
	@mkdir -p $(@D)
	$(CC) -o $@ $^ $(CAIRO_LIBS) -lm

EXPERIMENTS_ARGS ?=
experiments: deps-check trainer sim $(PLOT_BIN)
	tools/experiments --plot $(PLOT_BIN) --out docs $(EXPERIMENTS_ARGS)

# The smoke run needs fgplot built before make test runs it.
TESTS += tests/e2e/experiments_smoke.sh
tests/e2e/experiments_smoke.sh: $(PLOT_BIN)
