#!/usr/bin/env bash
# tests/e2e/p2os_aria.sh: what ARIA found in the simulated Pioneer, checked
# over a pseudo-terminal with an ARIA-like client (build/tests/p2os_probe):
# a VEL sent while the motors are off is discarded (no creep at ENABLE 1);
# MOVE 500 goes 0.5 m at SETV's speed and stops ("stopped" SIP, which
# ARIA's isMoveDone needs); HEAD turns to a heading; driven into a wall,
# the wheel speeds read 0, the pose stands, both stall bits are set; the
# world's rear ring gives 16 sonars; commands P2OS lacks are logged as
# ignored. Prints "N passed, M failed"; exit 0 when nothing failed.
set -u
cd "$(dirname "$0")/../.."
pass=0; fail=0
check() { # name, status
  if [ "$2" = 0 ]; then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL: $1"; fi
}
tmp=$(mktemp -d)
simpid=""
cleanup() { [ -n "$simpid" ] && kill "$simpid" 2>/dev/null; rm -rf "$tmp"; }
trap cleanup EXIT
PROBE=build/tests/p2os_probe

# A robot 3.6 m in front of a wall (its front at 2.185, the wall at 5.8):
# 12 s at 0.3 m/s after the MOVE; the client waits 20 s, so a loaded
# machine (the emulator steps on the wall clock) still gets there.
cat >"$tmp/aria.world" <<'W'
world aria
bounds 10 6
box 6 3 0.4 4
robot r1 pioneer2dx 2 3 0 goal 4 3
pose r1 truth
sonar-ring r1 rear
W

./sim --world "$tmp/aria.world" --p2os r1 --verbose --time-limit 90 >"$tmp/sim.out" 2>"$tmp/sim.err" &
simpid=$!
dev=""
for _ in $(seq 200); do
  dev=$(awk '/^p2os: robot r1 on /{print $NF; exit}' "$tmp/sim.out")
  [ -n "$dev" ] && break
  sleep 0.05
done
[ -n "$dev" ]; check "the emulator prints its pty" $?

timeout 80 "$PROBE" "$dev" VEL=300 wait=0.5 ENABLE=1 wait=1 \
  SETV=300 MOVE=500 stopped=8 wait=0.3 \
  HEAD=90 stopped=6 wait=0.3 HEAD=0 stopped=6 \
  c18=1 c224=0 \
  VEL=300 wait=20 wait=1 >"$tmp/probe.out" 2>"$tmp/probe.err"
rc=$? # before the message: its $(...) sets $?
check "the client runs (exit $rc: $(cat "$tmp/probe.err"))" $rc
line() { sed -n "${1}p" "$tmp/probe.out"; }
field() { echo "$1" | awk -v k="$2" '{ for (i = 1; i < NF; i++) if ($i == k) { print $(i + 1); exit } }'; }
near() { awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN { d = a - b; exit !(d <= t && d >= -t) }'; }

# 1. VEL 300 while the motors are off, then ENABLE 1: no motion.
l=$(line 2)
[ "$(field "$l" motors)" = 1 ] && near "$(field "$l" x)" 0 0.5
check "a VEL sent while the motors were off is not applied at ENABLE 1 ($l)" $?
grep -q 'VEL 300: discarded, the motors are off' "$tmp/sim.err"
check "the emulator logs the discarded VEL" $?

# 2. MOVE 500: 0.5 m ahead, stopped, still there a moment later.
l=$(line 3)
near "$(field "$l" x)" 500 15 && near "$(field "$l" y)" 0 3 && [ "$(field "$l" moving)" = 0 ]
check "MOVE 500 goes 0.5 m and stops ($l)" $?
l=$(line 4)
near "$(field "$l" x)" 500 15 && [ "$(field "$l" lvel)" = 0 ] && [ "$(field "$l" rvel)" = 0 ]
check "and stays stopped ($l)" $?

# 3. HEAD 90, HEAD 0.
l=$(line 5)
near "$(field "$l" th)" 90 1.5 && near "$(field "$l" x)" 500 15
check "HEAD 90 turns to 90 degrees in place ($l)" $?
l=$(line 7)
near "$(field "$l" th)" 0 1.5
check "HEAD 0 turns back ($l)" $?

# 4. Against the wall: wheels stand, pose stands, stalled.
l=$(line 8); l2=$(line 9)
near "$(field "$l" x)" 3615 40 && [ "$(field "$l" lvel)" = 0 ] && [ "$(field "$l" rvel)" = 0 ] &&
  [ "$(field "$l" stall)" = 3 ]
check "at the wall: wheel speeds 0, both stall bits ($l)" $?
near "$(field "$l2" x)" "$(field "$l" x)" 1 && [ "$(field "$l2" stall)" = 3 ]
check "the pose does not change while stalled ($l2)" $?

# 5. The rear ring: 16 sonars in every SIP.
[ "$(field "$(line 1)" sonars)" = 16 ] && [ "$(field "$(line 9)" sonars)" = 16 ]
check "the world's rear ring gives 16 sonars" $?

# 6. Commands P2OS lacks here are ignored, and say so.
grep -q 'CONFIG 1: ignored' "$tmp/sim.err" && grep -q '(command 224): unknown, ignored\|? 0: unknown, ignored' "$tmp/sim.err"
rc=$? # before the message: its $(...) sets $?
check "CONFIG and MobileSim's SIM_SET_POSE are ignored ($(grep -c ignored "$tmp/sim.err") lines)" $rc

kill -TERM "$simpid"; wait "$simpid"; rc=$?; simpid=""
check "the emulator exits 0 on SIGTERM (got $rc)" $rc

echo "$pass passed, $fail failed"
[ "$fail" = 0 ]
