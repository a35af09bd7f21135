#!/bin/sh
# bench/bench_learned.sh: issue 4's criterion from `make bench`: the whole
# controller learned from scratch as rules/learned.fcl was
# (tools/learn-controller: 40 learning runs, about 40 minutes on 2 cores),
# the wall time per base, and its successes on the five single-robot test
# worlds next to the file the repository carries. Prints figures; asserts
# nothing about them. BENCH_LEARNED=0 skips it.
set -eu
cd "$(dirname "$0")/.."
[ "${BENCH_LEARNED:-1}" = 0 ] && { echo "skipped (BENCH_LEARNED=0)"; exit 0; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
tools/learn-controller -o "$tmp/learned.fcl"
