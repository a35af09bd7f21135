#!/usr/bin/env bash
# tests/e2e/leave.sh: the selector's DistBug leave (firmware/nav/nav_select.c,
# nav_select_leave). A wall follower that sees the way to the goal free
# goes back to goal seeking, and finds doors and walls' ends the paper's
# leave rule follows past: on the first 20 validation worlds of doors,
# walls and traps (60 runs) it reaches the goal in 57 (51 with --leave off,
# when this was written), and --leave off is the selector without it.
# Also --leave refused when malformed, in trainer eval and fgctl.
set -u
cd "$(dirname "$0")/../.."
pass=0; fail=0
check() { if [ "$2" = 0 ]; then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL: $1"; fi; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

# successes LEAVE: the goals reached in the 60 runs
successes() {
  ./trainer eval --suite nav --family doors --family walls --family traps --worlds 20 \
    --jobs 2 --json --leave "$1" 2>/dev/null |
    python3 -c "import json,sys; print(json.load(sys.stdin)['overall']['successes'])"
}
on=$(successes on); off=$(successes off)
[ -n "$on" ] && [ "$on" -ge 55 ]; check "leave on: at least 55 of 60 goals (got $on)" $?
[ -n "$off" ] && [ "$off" -le $((on - 3)) ]; check "leave off: at least 3 fewer (got $off, on $on)" $?

a=$(./trainer eval --world u-trap --seeds 2 --json 2>/dev/null)
b=$(./trainer eval --world u-trap --seeds 2 --leave on --json 2>/dev/null)
[ -n "$a" ] && [ "$a" = "$b" ]; check "the leave is on by default" $?

./trainer eval --leave maybe >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] && grep -q "expected on or off" "$tmp/err"; check "trainer eval --leave maybe: exit 2" $?
./fgctl --hal sim --leave maybe >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] && grep -q "expected on or off" "$tmp/err"; check "fgctl --leave maybe: exit 2" $?
./fgctl --hal sim --help | grep -q -- '--leave on|off'; check "fgctl --help names --leave" $?
./trainer eval --help | grep -q -- '--leave on|off'; check "trainer eval --help names --leave" $?

echo "leave: $pass passed, $fail failed"
[ $fail -eq 0 ]
