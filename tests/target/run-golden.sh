#!/usr/bin/env bash
# tests/target/run-golden.sh: run the golden vectors (tests/target/golden.c)
# natively and on an emulated Cortex-M4 (qemu-system-arm -M mps2-an386,
# output through semihosting), and diff the two outputs line by line.
# `make target-test` and `make test` build both runners first.
#
# Environment: BUILD (build), GOLDEN_HOST (the host runner), GOLDEN_IMAGE
# (the target image), QEMU_SYSTEM_ARM (qemu-system-arm), GOLDEN_TIMEOUT
# (seconds for qemu, 120), GOLDEN_OUT (where the outputs are left,
# $BUILD/target-test/).
#
# Prints "golden: N passed, M failed" (N vectors identical, M not) last.
# Exit codes: 0 every vector bit-identical and both runs exited 0;
# 1 a difference, a failed or timed-out run, or a missing runner.
set -u
cd "$(dirname "$0")/../.." || exit 1
build=${BUILD:-build}
host=${GOLDEN_HOST:-$build/host/target-test/golden}
image=${GOLDEN_IMAGE:-$build/arm/target-test/golden.elf}
qemu=${QEMU_SYSTEM_ARM:-qemu-system-arm}
secs=${GOLDEN_TIMEOUT:-120}
outdir=${GOLDEN_OUT:-$build/target-test}
mkdir -p "$outdir"

fail() {
  echo "golden: $*"
  echo "golden: 0 passed, 1 failed"
  exit 1
}
[ -x "$host" ] || fail "$host: no host runner (make target-test builds it)"
[ -f "$image" ] || fail "$image: no target image (make target-test builds it)"
command -v "$qemu" >/dev/null 2>&1 || fail "$qemu not found (make deps installs qemu-system-arm)"

"$host" >"$outdir/host.txt" 2>"$outdir/host.err"
hrc=$?
timeout "$secs" "$qemu" -M mps2-an386 -nographic -monitor none -semihosting \
  -kernel "$image" </dev/null >"$outdir/qemu.txt" 2>"$outdir/qemu.err"
qrc=$?

summary() { # file: "N vectors, hash H" from its last line
  tail -n 1 "$1" | sed -nE 's/^# end: ([0-9]+ vectors, hash [0-9a-f]+).*/\1/p'
}
echo "golden: host: $(summary "$outdir/host.txt" || true) (exit $hrc, $outdir/host.txt)"
echo "golden: qemu mps2-an386: $(summary "$outdir/qemu.txt" || true) (exit $qrc, $outdir/qemu.txt)"

read -r pass nvfail hdrfail < <(awk '
  NR == FNR { h[FNR] = $0; hn = FNR; next }
  { q[FNR] = $0; qn = FNR }
  END {
    n = hn > qn ? hn : qn; pass = 0; fail = 0; other = 0
    for (i = 1; i <= n; i++) {
      line = (i in h) ? h[i] : q[i]
      same = (i in h) && (i in q) && h[i] == q[i]
      if (substr(line, 1, 1) != "#") { if (same) pass++; else fail++ }
      else if (!same) other++
    }
    print pass, fail, other
  }' "$outdir/host.txt" "$outdir/qemu.txt")

problems=0
if [ "$hrc" -ne 0 ]; then
  echo "golden: the host runner exited $hrc:"; sed 's/^/    /' "$outdir/host.err" | tail -n 5
  grep '^# error' "$outdir/host.txt" | head -n 5
  problems=1
fi
if [ "$qrc" -eq 124 ]; then
  echo "golden: qemu timed out after ${secs}s"; problems=1
elif [ "$qrc" -ne 0 ]; then
  echo "golden: qemu exited $qrc:"; sed 's/^/    /' "$outdir/qemu.err" | tail -n 5
  grep -E '^(# error|golden: fault)' "$outdir/qemu.txt" | head -n 5
  problems=1
fi
if ! tail -n 1 "$outdir/qemu.txt" | grep -q '^# end:'; then
  echo "golden: the target output is incomplete"; problems=1
fi
if [ "$nvfail" -ne 0 ] || [ "$hdrfail" -ne 0 ]; then
  echo "golden: host and qemu differ ($nvfail vector lines, $hdrfail other lines); the first differences:"
  diff "$outdir/host.txt" "$outdir/qemu.txt" | head -n 20 | sed 's/^/    /'
  problems=1
fi
if [ "$pass" -eq 0 ]; then
  echo "golden: no vectors ran"; problems=1
fi
if [ "$problems" -eq 0 ]; then
  echo "target-test: $pass vectors bit-identical on host and qemu mps2-an386"
fi
[ "$problems" -ne 0 ] && [ "$nvfail" -eq 0 ] && nvfail=1
echo "golden: $pass passed, $nvfail failed"
[ "$problems" -eq 0 ]
