#!/usr/bin/env bash
# tests/e2e/p2os_models.sh: fgctl --hal p2os against what MobileSim showed
# (issue 16):
#   - the emulator as a P3-DX with newer firmware (--subclass p3dx-sh, the
#     subclass MobileSim reports) over a pseudo-terminal: fgctl takes its
#     factors and drives to a goal; the banner names the pty, no baud rate;
#   - a robot of a subclass nobody knows (tests/e2e/p2os_fake.py on a pty):
#     refused, exit 1, before it was opened; --subclass p3dx-sh drives it;
#     --subclass with an unknown name: exit 2;
#   - a robot that pauses for 2 s (the hand-made robot frozen with SIGSTOP,
#     as MobileSim paused did): one link gap, and the steps after it are
#     not overruns (the loop used to count about every step after a pause:
#     49 of 50 here); the bound below leaves room for a step really late
#     on a loaded machine;
#   - a TCP server that resets the first connection as soon as it has
#     accepted it (p2os_fake.py reset-proxy in front of the emulator, in a
#     private network namespace): fgctl connects again and reaches the goal.
# No check is on a duration; `timeout` only keeps a broken build from
# hanging the suite. Prints "N passed, M failed".
set -u
cd "$(dirname "$0")/../.."
pass=0; fail=0
check() { # name, status
  if [ "$2" = 0 ]; then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL: $1"; fi
}
tmp=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done
  rm -rf "$tmp"
}
trap cleanup EXIT
FAKE=tests/e2e/p2os_fake.py

# Wait for a line matching $2 in file $1 from process $3; print its last word.
wait_line() {
  for _ in $(seq 200); do
    local w
    w=$(awk -v re="$2" '$0 ~ re {print $NF; exit}' "$1" 2>/dev/null)
    [ -n "$w" ] && { echo "$w"; return 0; }
    kill -0 "$3" 2>/dev/null || return 1
    sleep 0.05
  done
  return 1
}

# 1. The emulator says p3dx-sh (distance and sonar factors 1.0).
./sim --world open --p2os r1 --subclass p3dx-sh --time-limit 120 >"$tmp/sim.out" 2>"$tmp/sim.err" &
sim=$!; pids+=("$sim")
dev=$(wait_line "$tmp/sim.out" '^p2os: robot r1 on ' "$sim")
check "the emulator takes --subclass p3dx-sh and prints its pty" $?
timeout 90 ./fgctl --hal p2os "$dev" --goal 3,0 2>"$tmp/f1"
rc=$?
check "p3dx-sh: fgctl reaches 3,0 (exit 0, got $rc)" $rc
grep -Eq "robot r1 \(Pioneer p3dx-sh\) on $dev, a pseudo-terminal\$" "$tmp/f1"
check "p3dx-sh: the banner names the robot and the pty" $?
! grep -Eq 'baud|warning' "$tmp/f1"
check "p3dx-sh: no baud rate on a pty, no warning" $?
kill -TERM "$sim"; wait "$sim"
check "the emulator exits 0" $?
grep -q '^p2os: r1 collisions 0 ' "$tmp/sim.out"
rc=$? # before the message: its $(...) sets $?
check "p3dx-sh: no collision ($(grep collisions "$tmp/sim.out"))" $rc

# 2. A subclass fgctl does not know.
python3 "$FAKE" robot p9zz >"$tmp/fake.out" 2>"$tmp/fake.err" &
fk=$!; pids+=("$fk")
dev=$(wait_line "$tmp/fake.out" '^fake: robot on ' "$fk")
check "the hand-made robot prints its pty" $?
timeout 30 ./fgctl --hal p2os "$dev" --goal 3,0 --quiet 2>"$tmp/f2"
rc=$?
[ "$rc" = 1 ]; check "unknown subclass: exit 1 (got $rc)" $?
grep -q "$dev: robot 'r1' (Pioneer) says it is of subclass 'p9zz'" "$tmp/f2" &&
  grep -q 'known: p2dx, .*p3dx-sh' "$tmp/f2" && grep -q 'with --subclass NAME' "$tmp/f2"
check "unknown subclass: the message names it, the known ones and --subclass" $?
timeout 30 ./fgctl --hal p2os "$dev" --goal 3,0 --subclass p3dx-sh --time-limit 1.5 2>"$tmp/f3"
rc=$?
[ "$rc" = 6 ]; check "--subclass p3dx-sh: the robot is driven until the time limit (exit 6, got $rc)" $?
grep -q "robot r1 (Pioneer p9zz) on $dev, a pseudo-terminal, the factors of p3dx-sh (--subclass)" "$tmp/f3"
check "--subclass: the banner says whose factors are used" $?
kill -TERM "$fk"; wait "$fk"
grep -q '^fake: opens 1 sips [1-9]' "$tmp/fake.out"
rc=$? # before the message: its $(...) sets $?
check "the refused run never opened the robot; the --subclass run did ($(tail -n 1 "$tmp/fake.out"))" $rc
timeout 20 ./fgctl --hal p2os /dev/ttyS0 --goal 3,0 --subclass p9zz 2>"$tmp/f4"
rc=$?
[ "$rc" = 2 ] && grep -q -- '--subclass p9zz: not a model fgctl knows; expected one of p2dx' "$tmp/f4"
check "--subclass p9zz: exit 2 before any robot (got $rc)" $?
timeout 20 ./fgctl --hal sim --robot r1 --subclass p3dx 2>"$tmp/f5"
rc=$?
[ "$rc" = 2 ] && grep -q -- '--subclass is not for the simulator' "$tmp/f5"
check "--subclass with --hal sim: exit 2 (got $rc)" $?
./fgctl --hal p2os --help | grep -q -- '--subclass NAME'
check "--help lists --subclass" $?
./fgctl --hal p2os --help | grep -q 'An overrun is a step that took longer than the'
check "--help says what an overrun is" $?

# 3. The robot pauses for 2 s mid-run.
python3 "$FAKE" robot p3dx-sh >"$tmp/fake2.out" 2>"$tmp/fake2.err" &
fk=$!; pids+=("$fk")
dev=$(wait_line "$tmp/fake2.out" '^fake: robot on ' "$fk")
timeout 60 ./fgctl --hal p2os "$dev" --goal 3,0 --time-limit 9 2>"$tmp/f7" &
fg=$!
wait_line "$tmp/f7" 'robot r1 \(Pioneer' "$fg" >/dev/null
check "pause: fgctl drives the hand-made robot" $?
sleep 1; kill -STOP "$fk"; sleep 2; kill -CONT "$fk"
wait "$fg"
rc=$?
[ "$rc" = 6 ]; check "pause: the run goes on to the time limit (exit 6, got $rc)" $?
summary=$(grep 'time limit reached' "$tmp/f7")
over=$(echo "$summary" | sed -nE 's/.* ([0-9]+) overruns.*/\1/p')
gaps=$(echo "$summary" | sed -nE 's/.* ([0-9]+) link gaps.*/\1/p')
[ -n "$gaps" ] && [ "$gaps" -ge 1 ]
check "pause: counted as a link gap ($summary)" $?
[ -n "$over" ] && [ "$over" -lt 10 ]
check "pause: the steps after it are not overruns ($over)" $?
kill -TERM "$fk"; wait "$fk"

# 4. A TCP server that resets the first connection right after accepting it.
if unshare -n true 2>/dev/null; then
  unshare -n bash -c '
    set -u
    ip link set lo up || exit 3
    t=$1
    ./sim --world open --p2os r1 --p2os-tcp 8102 --time-limit 90 >"$t/sim3.out" 2>"$t/sim3.err" & sp=$!
    python3 tests/e2e/p2os_fake.py reset-proxy 8101 8102 >"$t/proxy.out" 2>&1 & pp=$!
    for _ in $(seq 200); do
      grep -q "^p2os: robot r1 on tcp:" "$t/sim3.out" && grep -q listening "$t/proxy.out" && break
      sleep 0.05
    done
    timeout 60 ./fgctl --hal p2os tcp:127.0.0.1:8101 --goal 3,0.5 2>"$t/f6"; rc=$?
    kill $pp; kill -TERM $sp; wait $sp
    exit $rc' _ "$tmp"
  rc=$?
  check "a reset right after accept: fgctl connects again and reaches the goal (exit 0, got $rc)" $rc
  [ "$(grep -c '^proxy: reset$' "$tmp/proxy.out")" = 1 ] && grep -q '^proxy: forwarded$' "$tmp/proxy.out"
  check "the first connection was reset, the next one forwarded" $?
  grep -q 'robot r1 (Pioneer p2dx) on tcp:127.0.0.1:8101, TCP$' "$tmp/f6"
  check "the banner names the TCP link, no baud rate" $?
  grep -q '^p2os: r1 collisions 0 ' "$tmp/sim3.out"
  check "no collision over TCP" $?
else
  echo "note: unshare -n unavailable: the reset after accept not checked"
fi

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
