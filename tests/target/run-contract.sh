#!/usr/bin/env bash
# tests/target/run-contract.sh: the firmware contracts (firmware/fw_assert.h)
# on an emulated Cortex-M4 (qemu-system-arm -M mps2-an386), against the
# checked core build/arm/checked/libfgfw-arm.a and the test harness's
# handler (tests/target/fw_assert_harness.c). `make target-test` and
# `make test` build the images first.
#
#   1. the golden vectors on the checked core (golden-checked.elf) against
#      the host runner: the checks change no bit and none of them fails
#      (tests/target/run-golden.sh, outputs in $BUILD/target-test/checked/);
#   2. tests/target/contract.c, case none: 50 good steps, exit 0;
#   3. each of its cases that breaks a contract (step, select, drive,
#      engine): qemu must exit 3, the handler must have stopped the motors
#      ("motors 0 0"), the line it got must be that of the check, and the
#      call site it names (its return address, through addr2line) must be
#      in the function whose contract was broken.
#
# Environment: BUILD (build), QEMU_SYSTEM_ARM (qemu-system-arm),
# GOLDEN_TIMEOUT (seconds per qemu run, 120), ADDR2LINE
# (arm-none-eabi-addr2line).
# Prints "contract: N passed, M failed" last; exit 0 when nothing failed.
set -u
cd "$(dirname "$0")/../.." || exit 1
build=${BUILD:-build}
qemu=${QEMU_SYSTEM_ARM:-qemu-system-arm}
secs=${GOLDEN_TIMEOUT:-120}
addr2line=${ADDR2LINE:-arm-none-eabi-addr2line}
image=$build/arm/target-test/contract.elf
outdir=$build/target-test/contract
mkdir -p "$outdir"
pass=0
failed=0

ok() { echo "contract: ok: $*"; pass=$((pass + 1)); }
bad() { echo "contract: FAILED: $*"; failed=$((failed + 1)); }

# 1. the golden vectors on the checked core
if BUILD=$build GOLDEN_IMAGE=$build/arm/target-test/golden-checked.elf GOLDEN_OUT=$build/target-test/checked \
  QEMU_SYSTEM_ARM=$qemu GOLDEN_TIMEOUT=$secs tests/target/run-golden.sh >"$outdir/golden.txt" 2>&1; then
  ok "golden vectors on the checked core: $(grep '^target-test:' "$outdir/golden.txt" | sed 's/^target-test: //')"
else
  bad "golden vectors on the checked core:"
  sed 's/^/    /' "$outdir/golden.txt" | tail -n 12
fi

[ -f "$image" ] || { bad "$image: no image (make target-test builds it)"; echo "contract: $pass passed, $failed failed"; exit 1; }

# run CASE: qemu on the image with CASE as the semihosting command line;
# sets rc and leaves the output in $outdir/CASE.txt (stdout) and
# $outdir/CASE.err (stderr: the semihosting console's SYS_WRITE0)
run() {
  timeout "$secs" "$qemu" -M mps2-an386 -nographic -monitor none \
    -semihosting-config enable=on,target=native,arg=contract,arg="$1" \
    -kernel "$image" </dev/null >"$outdir/$1.txt" 2>"$outdir/$1.err"
  rc=$?
}

# 2. good use
run none
if [ "$rc" -eq 0 ] && grep -q '^contract: none: 50 steps, no contract broken' "$outdir/none.txt"; then
  ok "none: $(grep '^contract: none' "$outdir/none.txt" | sed 's/^contract: none: //'), exit 0"
else
  bad "none: exit $rc"; sed 's/^/    /' "$outdir/none.txt" "$outdir/none.err" | tail -n 5
fi

# 3. broken contracts: case, the function, its file, the check's text there
while read -r case fn file check; do
  run "$case"
  out=$outdir/$case.txt
  # SYS_WRITE0 (the handler's) goes to qemu's stderr, printf to stdout
  stop=$(cat "$out" "$outdir/$case.err" | grep '^fw_assert: stopped:' | tail -n 1)
  want=$(grep -nF "$check" "$file" | head -n 1 | cut -d: -f1)
  line=$(echo "$stop" | sed -nE 's/.* line ([0-9]+),.*/\1/p')
  from=$(echo "$stop" | sed -nE 's/.* called from 0x([0-9a-f]+),.*/\1/p')
  where=""
  if [ -n "$from" ]; then
    # the return address, less the Thumb bit and the 4-byte bl: the call
    where=$("$addr2line" -f -e "$image" "$(printf '0x%x' $((16#$from - 5)))" | head -n 1)
  fi
  why=""
  [ "$rc" -eq 3 ] || why="$why exit $rc (3 expected);"
  [ -n "$stop" ] || why="$why the handler did not run;"
  echo "$stop" | grep -q 'motors 0 0$' || why="$why the motors were not stopped;"
  [ -n "$want" ] && [ "$line" = "$want" ] || why="$why line ${line:-?}, the check is at $file:${want:-?};"
  [ "$where" = "$fn" ] || why="$why called from ${where:-?}, $fn expected;"
  if [ -z "$why" ]; then
    ok "$case: $fn ($file:$line) stopped the motors, exit 3"
  else
    bad "$case:$why"; sed 's/^/    /' "$out" "$outdir/$case.err" | tail -n 5
  fi
done <<'CASES'
step nav_step firmware/nav/nav_step.c FW_REQUIRE(c != 0 && s != 0 && cmd != 0);
select nav_select_update firmware/nav/nav_select.c FW_REQUIRE(d->selector <= NAV_SEL_FIXED);
drive nav_drive_update firmware/nav/nav_drive.c FW_REQUIRE(dt_ms <= NAV_MAX_DT_MS);
engine fz_defuzzify firmware/fuzzy/fz_defuzzify.c FW_REQUIRE(o < e->n_outputs
CASES

echo "contract: $pass passed, $failed failed"
[ "$failed" -eq 0 ]
