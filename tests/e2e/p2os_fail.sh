#!/usr/bin/env bash
# tests/e2e/p2os_fail.sh: fgctl --hal p2os when things go wrong, against
# the emulated Pioneer (./sim --p2os) over a pseudo-terminal:
#   - a robot that does not answer (the emulator frozen with SIGSTOP): open
#     fails, exit 4, a message naming the port and the baud rates tried;
#   - a robot that falls silent mid-run (SIGSTOP): fgctl stops sending
#     motion, tries to reconnect, gives up: exit 4 (robot link lost);
#   - a robot that disappears mid-run (the emulator killed: the pty hangs
#     up): exit 4;
#   - fgctl interrupted (SIGTERM) mid-run: exit 5, and the robot was sent
#     STOP then CLOSE;
#   - bad devices and options: exit 4 / 2 with a message.
# No check is on a duration; `timeout` only keeps a broken build from
# hanging the suite. Prints "N passed, M failed".
set -u
cd "$(dirname "$0")/../.."
# One check connects to a TCP port: the script runs in a network namespace
# of its own.
if [ -z "${FGCTL_IN_NETNS:-}" ]; then
  FGCTL_IN_NETNS=1 exec tools/in-netns "$0" "$@"
fi
pass=0; fail=0
check() { # name, status
  if [ "$2" = 0 ]; then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL: $1"; fi
}
tmp=$(mktemp -d)
simpid=""
cleanup() {
  if [ -n "$simpid" ]; then kill -CONT "$simpid" 2>/dev/null; kill "$simpid" 2>/dev/null; fi
  rm -rf "$tmp"
}
trap cleanup EXIT

start_sim() {
  ./sim "$@" >"$tmp/sim.out" 2>"$tmp/sim.err" &
  simpid=$!
  dev=""
  for _ in $(seq 200); do
    dev=$(awk '/^p2os: robot r1 on /{print $NF; exit}' "$tmp/sim.out")
    [ -n "$dev" ] && return 0
    kill -0 "$simpid" 2>/dev/null || return 1
    sleep 0.05
  done
  return 1
}
stop_sim() { kill -CONT "$simpid" 2>/dev/null; kill -TERM "$simpid"; wait "$simpid"; local rc=$?; simpid=""; return $rc; }

# Wait until fgctl has printed a progress line with the robot moving.
wait_moving() { # pid file
  for _ in $(seq 200); do
    grep -q 'robot r1 (Pioneer' "$2" 2>/dev/null && return 0
    kill -0 "$1" 2>/dev/null || return 1
    sleep 0.05
  done
  return 1
}

# 1. Nothing answers: the emulator is frozen before fgctl opens the port.
start_sim --world open --p2os r1 --time-limit 120
check "emulator up" $?
kill -STOP "$simpid"
timeout 60 ./fgctl --hal p2os "$dev" --goal 3,0 --quiet 2>"$tmp/err1"
rc=$?
[ "$rc" = 4 ]; check "no answer: exit 4 (got $rc)" $?
grep -q "$dev: no answer from the robot at 9600, 19200, 38400, 57600, 115200 baud" "$tmp/err1"
check "no answer: the message names the port and the rates tried" $?
grep -q 'switched on' "$tmp/err1"
check "no answer: the message says what to check" $?
stop_sim
check "emulator exits 0" $?

# 2. The robot falls silent mid-run.
start_sim --world open --p2os r1 --time-limit 120
timeout 60 ./fgctl --hal p2os "$dev" --goal 8,0 2>"$tmp/err2" &
fg=$!
wait_moving "$fg" "$tmp/err2"
check "silent mid-run: fgctl drives" $?
sleep 2
kill -STOP "$simpid"
wait "$fg"
rc=$?
[ "$rc" = 4 ]; check "silent mid-run: exit 4 (got $rc)" $?
grep -q 'robot link lost' "$tmp/err2" && grep -q 'no information packet' "$tmp/err2"
check "silent mid-run: robot link lost, no information packet" $?
grep -Eq '[1-9][0-9]* link gaps' "$tmp/err2"
check "silent mid-run: the gap was counted (motion stopped)" $?
stop_sim
grep -q '^p2os: r1 collisions 0 at goal no' "$tmp/sim.out"
check "silent mid-run: no collision, not at the goal" $?

# 3. The robot disappears mid-run (the emulator dies: the pty hangs up).
start_sim --world open --p2os r1 --time-limit 120
timeout 60 ./fgctl --hal p2os "$dev" --goal 8,0 2>"$tmp/err3" &
fg=$!
wait_moving "$fg" "$tmp/err3"
sleep 1
kill -KILL "$simpid"; wait "$simpid" 2>/dev/null; simpid=""
wait "$fg"
rc=$?
[ "$rc" = 4 ]; check "robot gone: exit 4 (got $rc)" $?
grep -q 'robot link lost' "$tmp/err3"
check "robot gone: robot link lost" $?

# 4. fgctl interrupted: the robot is stopped and the connection closed.
start_sim --world open --p2os r1 --verbose --time-limit 120
timeout 60 ./fgctl --hal p2os "$dev" --goal 8,0 2>"$tmp/err4" &
fg=$!
wait_moving "$fg" "$tmp/err4"
sleep 1.5
kill -TERM "$fg"
wait "$fg"
rc=$?
[ "$rc" = 5 ]; check "SIGTERM: exit 5 (got $rc)" $?
grep -q 'interrupted' "$tmp/err4"
check "SIGTERM: reported as interrupted" $?
sleep 0.5
awk '/p2os: r1: STOP/ { s = NR } /p2os: r1: CLOSE/ { c = NR } END { exit !(s && c && s < c) }' "$tmp/sim.err"
check "SIGTERM: the robot got STOP, then CLOSE" $?
stop_sim
grep -q '^p2os: r1 collisions 0 ' "$tmp/sim.out"
check "SIGTERM: no collision" $?

# 5. Bad devices and options.
timeout 20 ./fgctl --hal p2os /nonexistent/ttyUSB9 --goal 1,0 --quiet 2>"$tmp/err5"
rc=$?
[ "$rc" = 4 ] && grep -q '/nonexistent/ttyUSB9: cannot open' "$tmp/err5"
check "a missing device: exit 4 with a message (got $rc)" $?
timeout 20 ./fgctl --hal p2os /dev/null --goal 1,0 --quiet 2>"$tmp/err6"
rc=$?
[ "$rc" = 4 ] && grep -q 'not a serial port' "$tmp/err6"
check "not a serial port: exit 4 (got $rc)" $?
timeout 20 ./fgctl --hal p2os --goal 1,0 2>"$tmp/err7"
rc=$?
[ "$rc" = 2 ] && grep -q 'no device' "$tmp/err7"
check "no device: exit 2 (got $rc)" $?
timeout 20 ./fgctl --hal p2os /dev/ttyS0 --baud 1234 --goal 1,0 2>"$tmp/err8"
rc=$?
[ "$rc" = 2 ] && grep -q 'expected 9600, 19200, 38400, 57600 or 115200' "$tmp/err8"
check "a bad baud rate: exit 2 (got $rc)" $?
timeout 20 ./fgctl --hal p2os tcp:127.0.0.1:1 --goal 1,0 --quiet 2>"$tmp/err9"
rc=$?
[ "$rc" = 4 ] && grep -q 'cannot connect' "$tmp/err9"
check "nobody on the TCP port: exit 4 (got $rc)" $?
timeout 20 ./fgctl --hal p2os /dev/ttyS0 --goal 1,0 --log /nonexistent/dir/x.lcmlog 2>"$tmp/err10"
rc=$?
[ "$rc" = 3 ] && grep -q 'cannot create the log: /nonexistent/dir/x.lcmlog: cannot create the file: no directory' "$tmp/err10"
check "a log that cannot be created: exit 3 before any robot (got $rc)" $?

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
