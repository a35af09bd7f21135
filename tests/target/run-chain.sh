#!/usr/bin/env bash
# tests/target/run-chain.sh: the 8 KiB controller image defuzzifies chains
# only and infers by rule grid only (FZ_CHAIN_ONLY, FZ_GRID_ONLY:
# firmware/fuzzy/fz_defuzzify.c, fz_infer.c; docs/firmware.md, "The
# images"). Its controller must step exactly as the general one: the
# golden runner linked with those two objects (golden-chain.elf) runs on
# qemu mps2-an386, and every nav vector (the default controller's steps)
# must be bit-identical to the host runner's, which takes any engine. The
# other sections are not compared: their engines have outputs that are no
# chain or no grid, which this image answers as if nothing fired (a broken
# contract, see fz_defuzzify and fz_infer), and the classifier system's
# auction table, which has no grid, is refused by nav_init (NAV_ERR_GRID):
# that part of the learning runs in the classifier-system image.
#
# Environment: BUILD (build), QEMU_SYSTEM_ARM (qemu-system-arm),
# GOLDEN_TIMEOUT (seconds for qemu, 120).
# Prints "chain: N passed, M failed" last (nav vectors); exit 0 when every
# nav vector is identical and there are some.
set -u
cd "$(dirname "$0")/../.." || exit 1
build=${BUILD:-build}
host=$build/host/target-test/golden
image=$build/arm/target-test/golden-chain.elf
qemu=${QEMU_SYSTEM_ARM:-qemu-system-arm}
secs=${GOLDEN_TIMEOUT:-120}
outdir=$build/target-test/chain
mkdir -p "$outdir"

fail() {
  echo "chain: $*"
  echo "chain: 0 passed, 1 failed"
  exit 1
}
[ -x "$host" ] || fail "$host: no host runner (make target-test builds it)"
[ -f "$image" ] || fail "$image: no image (make target-test builds it)"

"$host" >"$outdir/host.txt" 2>"$outdir/host.err" || fail "the host runner exited $?"
timeout "$secs" "$qemu" -M mps2-an386 -nographic -monitor none -semihosting \
  -kernel "$image" </dev/null >"$outdir/qemu.txt" 2>"$outdir/qemu.err"
qrc=$?
# The classifier system's section ends in an error here (its auction table
# has no rule grid, which nav_init in this image refuses): exit 1 with a
# complete output is expected; a fault, a timeout or a cut output is not.
if [ "$qrc" -ne 0 ] && [ "$qrc" -ne 1 ]; then
  fail "qemu exited $qrc: $(tail -n 3 "$outdir/qemu.err")"
fi
if grep -q '^golden: fault' "$outdir/qemu.txt" || ! tail -n 1 "$outdir/qemu.txt" | grep -q '^# end:'; then
  fail "the chain-only image faulted or stopped early: $(tail -n 2 "$outdir/qemu.txt")"
fi
grep '^nav ' "$outdir/host.txt" >"$outdir/host-nav.txt"
grep '^nav ' "$outdir/qemu.txt" >"$outdir/qemu-nav.txt"
n=$(wc -l <"$outdir/host-nav.txt")
[ "$n" -gt 0 ] || fail "no nav vectors in $outdir/host.txt"
bad=$(diff "$outdir/host-nav.txt" "$outdir/qemu-nav.txt" | grep -c '^<')
if [ "$bad" -ne 0 ]; then
  echo "chain: the chain-only image steps differently; the first differences:"
  diff "$outdir/host-nav.txt" "$outdir/qemu-nav.txt" | head -n 10 | sed 's/^/    /'
  echo "chain: $((n - bad < 0 ? 0 : n - bad)) passed, $bad failed"
  exit 1
fi
echo "chain: $n nav vectors of the chain-only image bit-identical to the host's"
echo "chain: $n passed, 0 failed"
