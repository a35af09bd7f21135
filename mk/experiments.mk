# mk/experiments.mk: the experiments (docs/experiments.md) and their figures.
#
#   make experiments       every experiment, fixed seeds, two processes at a
#                          time; writes docs/results.md and docs/results/*.png
#                          (each figure drawn by tools/figures.py, matplotlib,
#                          beside its data .tsv)
#   tests/e2e/experiments_smoke.sh   one seed, short runs, into a temp dir
#
# tools/experiments runs on /usr/bin/python3 (its first line): Debian's,
# with python3-matplotlib (tools/deps), whatever python3 is first on PATH.
# EXPERIMENTS_ARGS passes options to tools/experiments (e.g. --seeds 40).

EXPERIMENTS_ARGS ?=
experiments: deps-check trainer sim
	tools/experiments --out docs $(EXPERIMENTS_ARGS)

TESTS += tests/e2e/experiments_smoke.sh
