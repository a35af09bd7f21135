#!/bin/sh
# bench/bench_learned.sh: issue 18's `make learned` from `make bench`: the
# whole controller learned from scratch as rules/learned.fcl was
# (tools/learn-controller: the paper's classifier system, 4 runs a base on
# the suite's train split, chosen on its validation split; about 5 minutes
# on 2 cores), the wall time per base, whether it is rules/learned.fcl byte
# for byte, its validation sample next to the expert's, then the suite's
# test split for it and the expert (reported, not chosen on). Prints
# figures; asserts nothing about them. BENCH_LEARNED=0 skips it.
set -eu
cd "$(dirname "$0")/.."
[ "${BENCH_LEARNED:-1}" = 0 ] && { echo "skipped (BENCH_LEARNED=0)"; exit 0; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
tools/learn-controller -o "$tmp/learned.fcl"
# The suite's test split, scored for the report only (nothing is chosen on
# it): the learned controller and the expert, each with
# the guard, mean of families and pooled.
test_split() { # [--rules FILE]
    ./trainer eval --suite nav --split test --jobs 2 "$@" 2>/dev/null | tail -2 | tr '\n' ' '
}
echo "test split, $tmp/learned.fcl: $(test_split --rules "$tmp/learned.fcl")"
echo "test split, the expert: $(test_split)"
