#!/usr/bin/env bash
# tests/e2e/fgctl_infer.sh: fgctl infer end to end: CSV in, CSV out, and
# the error messages and exit codes for bad input.
set -u
cd "$(dirname "$0")/../.."
pass=0; fail=0
check() { # name, condition result
  if [ "$2" = 0 ]; then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL: $1"; fi
}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

# 1. Built-in rules, columns in another order than the block's.
printf 'Front,Heading,Right,Left\n3,0,3,3\n0.2,0,3,3\n3,90,3,3\n3,-90,3,3\n' | ./fgctl infer --base BG >"$tmp/out" 2>"$tmp/err"
check "infer exits 0" $?
check "header names outputs" "$(head -n1 "$tmp/out" | grep -qx 'LinVel,RotVel'; echo $?)"
check "one row per input row" "$([ "$(wc -l <"$tmp/out")" -eq 5 ]; echo $?)"
# free way ahead: fast and straight; wall ahead: slow; goal left: turn left; right: turn right
awk -F, 'NR==2 { exit !($1 > 0.3 && $2 > -1 && $2 < 1) }' "$tmp/out"; check "free ahead: fast, straight" $?
awk -F, 'NR==3 { exit !($1 < 0.1 && ($2 > 30 || $2 < -30)) }' "$tmp/out"; check "wall ahead: stop and turn" $?
awk -F, 'NR==4 { exit !($2 > 30) }' "$tmp/out"; check "goal left: turn left" $?
awk -F, 'NR==5 { exit !($2 < -30) }' "$tmp/out"; check "goal right: turn right" $?

# 2. A rule file on disk, another block.
printf 'Left,Front,Right,Heading\n0.8,3,3,0\n' | ./fgctl infer --rules rules/expert.fcl --base BL >"$tmp/out" 2>"$tmp/err"
check "file rules exit 0" $?
awk -F, 'NR==2 { exit !($1 > 0.3 && $2 > -5 && $2 < 5) }' "$tmp/out"; check "BL: wall at the right distance, follow" $?

# 3. Errors: file:line: message, and exit codes.
printf 'Heading,Left,Front,Bogus\n' | ./fgctl infer --base BG >/dev/null 2>"$tmp/err"
check "unknown column exits 1" "$([ $? -eq 1 ]; echo $?)"
check "unknown column message" "$(grep -q "^stdin:1: unknown column 'Bogus'" "$tmp/err"; echo $?)"
printf 'Heading,Left,Front,Right\n0,1,1,1\n0,1,x,1\n' | ./fgctl infer --base BG >/dev/null 2>"$tmp/err"
check "bad number exits 1" "$([ $? -eq 1 ]; echo $?)"
check "bad number names line 3" "$(grep -q "^stdin:3: 'x' for input 'Front' is not a number" "$tmp/err"; echo $?)"
# The numbers are host/io/num.h's, inside |x| < 32768; spaces around a field are the CSV's.
printf 'Heading,Left,Front,Right\n 0 ,1e0,0x1,\t1\n' | ./fgctl infer --base BG >"$tmp/out" 2>"$tmp/err"
check "numbers with spaces around, exponents, hex: exit 0" "$([ $? -eq 0 ] && [ "$(wc -l <"$tmp/out")" -eq 2 ]; echo $?)"
for bad in nan inf 1e999 32768 -32768 1x 1,5; do
  printf 'Heading,Left,Front,Right\n0,1,1,%s\n' "$bad" | ./fgctl infer --base BG >/dev/null 2>"$tmp/err"; rc=$?
  [ $rc -eq 1 ] && grep -q "^stdin:2: .* for input 'Right' is not a number\|^stdin:2: 5 values" "$tmp/err"
  check "Right = $bad: exit 1, line 2 named" $?
done
printf 'Heading,Left,Front,Right\n0,1,1\n' | ./fgctl infer --base BG >/dev/null 2>"$tmp/err"
check "short row exits 1" "$([ $? -eq 1 ]; echo $?)"
check "short row message" "$(grep -q '^stdin:2: 3 values, expected 4' "$tmp/err"; echo $?)"
printf 'x\n' | ./fgctl infer --base NOPE >/dev/null 2>"$tmp/err"
check "unknown base exits 1" "$([ $? -eq 1 ]; echo $?)"
printf 'FUNCTION_BLOCK X\nVAR_INPUT\n' >"$tmp/bad.fcl"
printf 'x\n' | ./fgctl infer --rules "$tmp/bad.fcl" >/dev/null 2>"$tmp/err"
check "bad rule file exits 1" "$([ $? -eq 1 ]; echo $?)"
check "bad rule file names file:line" "$(grep -q "^$tmp/bad.fcl:[0-9]*: " "$tmp/err"; echo $?)"
./fgctl infer --bogus </dev/null >/dev/null 2>&1
check "bad option exits 2" "$([ $? -eq 2 ]; echo $?)"
./fgctl infer --help | grep -q 'Exit codes'; check "help" $?

echo "fgctl-infer: $pass passed, $fail failed"
[ $fail -eq 0 ]
