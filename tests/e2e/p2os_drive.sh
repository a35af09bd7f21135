#!/usr/bin/env bash
# tests/e2e/p2os_drive.sh: ./sim emulates the `open` world's Pioneer over a
# pseudo-terminal (and then over TCP on 127.0.0.1, in a private network
# namespace), and ./fgctl --hal p2os
# drives it to the world's goal, given in the robot's start frame as a real
# robot would need it: no collision, at the goal (what the emulator prints
# at exit). The run is logged (--log) and the log replays: read back event
# by event, and played with lcm-logplayer onto udpm inside a private
# network namespace, where lcm-logger records the same events again.
# Prints "N passed, M failed"; exit 0 when nothing failed.
set -u
cd "$(dirname "$0")/../.."
# Part 2 listens on a TCP port: the whole script runs in a network
# namespace of its own.
if [ -z "${FGCTL_IN_NETNS:-}" ]; then
  FGCTL_IN_NETNS=1 exec tools/in-netns "$0" "$@"
fi
pass=0; fail=0
check() { # name, status
  if [ "$2" = 0 ]; then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL: $1"; fi
}
tmp=$(mktemp -d)
simpid=""
cleanup() { [ -n "$simpid" ] && kill "$simpid" 2>/dev/null; rm -rf "$tmp"; }
trap cleanup EXIT
LOGREAD=build/tests/test_svc
source tests/e2e/svc_lib.sh

# Start the emulator with the given arguments; wait for its "on DEVICE" line.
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
stop_sim() { kill -TERM "$simpid"; wait "$simpid"; local rc=$?; simpid=""; return $rc; }

# The goal in the robot's start frame, from the world's start pose and goal.
read -r x0 y0 deg gx gy < <(./sim --write-world open | awk '$1 == "robot" && $2 == "r1" { print $4, $5, $6, $8, $9 }')
goal=$(awk -v x0="$x0" -v y0="$y0" -v d="$deg" -v gx="$gx" -v gy="$gy" 'BEGIN {
  t = d * atan2(0, -1) / 180; dx = gx - x0; dy = gy - y0
  printf "%.3f,%.3f", cos(t) * dx + sin(t) * dy, -sin(t) * dx + cos(t) * dy }')
[ -n "$goal" ]; check "the goal in the start frame ($goal) from the world file" $?

# 1. Over a pseudo-terminal, with a log.
start_sim --world open --p2os r1 --time-limit 150
check "the emulator prints its pty" $?
case "$dev" in /dev/pts/*) ok=0 ;; *) ok=1 ;; esac
check "the device is a pty ($dev)" $ok
timeout 120 ./fgctl --hal p2os "$dev" --goal "$goal" --log "$tmp/run.lcmlog" 2>"$tmp/fgctl.err"
rc=$?
check "fgctl reaches the goal (exit 0, got $rc)" $rc
grep -Eq 'robot r1 \(Pioneer p2dx\) on /dev/pts/[0-9]+, a pseudo-terminal$' "$tmp/fgctl.err" &&
  ! grep -q 'baud' "$tmp/fgctl.err"
check "fgctl says what answered, on a pty without a baud rate" $?
grep -q 'reached the goal' "$tmp/fgctl.err"
check "fgctl reports the goal reached" $?
stop_sim
check "the emulator exits 0 on SIGTERM" $?
grep -q '^p2os: r1 collisions 0 at goal yes' "$tmp/sim.out"
rc=$? # before the message: its $(...) sets $?
check "no collision, at the goal (emulator: $(grep collisions "$tmp/sim.out"))" $rc
# The log read back: every event decodes.
log_check "--log" "$tmp/run.lcmlog" r1
frames=$log_frames cmds=$log_cmds desc=$log_desc
counts=$("$LOGREAD" --count "$tmp/run.lcmlog")
states=$(echo "$counts" | awk '{print $10}')
[ "${states:-0}" -ge $(( ${frames:-0} - 1 )) ] && [ "${states:-0}" -le "${frames:-0}" ]
check "the controller's state of every step is in the log too ($states for $frames frames; docs/viewer.md)" $?

# Replay it with lcm-logplayer onto udpm in a private network namespace;
# lcm-logger records what goes by.
if command -v lcm-logplayer >/dev/null && command -v lcm-logger >/dev/null && unshare -n true 2>/dev/null; then
  unshare -n bash -c '
    set -u
    ip link set lo up && ip route add 224.0.0.0/4 dev lo || exit 3
    url="udpm://239.255.76.67:7667?ttl=0"
    lcm-logger -q -f --lcm-url="$url" "$1/replay.lcmlog" >/dev/null 2>&1 & lg=$!
    sleep 0.5
    lcm-logplayer -s 8 --lcm-url="$url" "$1/run.lcmlog" >/dev/null 2>&1; rc=$?
    sleep 0.5
    kill -INT $lg; wait $lg
    exit $rc' _ "$tmp"
  check "lcm-logplayer plays the log" $?
  replay=$("$LOGREAD" --count "$tmp/replay.lcmlog")
  check "the replay decodes ($replay)" $?
  [ "$(echo "$replay" | awk '{print $4, $6, $2}')" = "$frames $cmds $desc" ]
  check "the replay carries every frame, command and description" $?
else
  echo "note: lcm-logplayer, lcm-logger or unshare -n unavailable: replay not checked"
fi

# 2. Over TCP on 127.0.0.1 (MobileSim's way), a nearer goal.
for _ in 1 2 3 4 5; do
  port=$((20000 + RANDOM % 30000))
  start_sim --world open --p2os r1 --p2os-tcp "$port" --time-limit 90 && break
  wait "$simpid" 2>/dev/null; simpid=""
done
[ "$dev" = "tcp:127.0.0.1:$port" ]
check "the emulator listens on $dev" $?
timeout 60 ./fgctl --hal p2os "$dev" --goal 3,0.5 2>"$tmp/fgctl.err"
rc=$?
check "fgctl over TCP reaches 3,0.5 (exit 0, got $rc)" $rc
grep -q "robot r1 (Pioneer p2dx) on tcp:127.0.0.1:$port, TCP\$" "$tmp/fgctl.err"
check "fgctl over TCP says what answered" $?
stop_sim
check "the TCP emulator exits 0" $?
grep -q '^p2os: r1 collisions 0 ' "$tmp/sim.out"
check "no collision over TCP" $?

# 3. An external localiser (the paper's overhead camera): a fix of the
# robot's world pose at the start over LCM udpm (in a private network
# namespace), the goal in the world frame; the odometry carries the pose.
if unshare -n true 2>/dev/null; then
  unshare -n bash -c '
    set -u
    ip link set lo up && ip route add 224.0.0.0/4 dev lo || exit 3
    url="udpm://239.255.76.67:7667?ttl=0"
    t=$1; x0=$2; y0=$3; deg=$4; gx=$5; gy=$6
    ./sim --world open --p2os r1 --time-limit 120 >"$t/sim3.out" 2>"$t/sim3.err" & sp=$!
    dev=""
    for _ in $(seq 200); do
      dev=$(awk "/^p2os: robot r1 on /{print \$NF; exit}" "$t/sim3.out"); [ -n "$dev" ] && break; sleep 0.05
    done
    timeout 100 ./fgctl --hal p2os "$dev" --pose-lcm CAMERA_POSE --lcm "$url" --goal "$gx,$gy" \
      2>"$t/fgctl3.err" & fp=$!
    # One fix of the start pose once fgctl is connected (and subscribed),
    # before anything moves: it waits for it.
    for _ in $(seq 400); do
      grep -q "robot r1 (Pioneer" "$t/fgctl3.err" 2>/dev/null && break; sleep 0.05
    done
    sleep 0.3
    build/tests/test_svc --publish-pose "$url" CAMERA_POSE "$x0" "$y0" "$deg" 1 0.1
    wait $fp; rc=$?
    kill -TERM $sp; wait $sp
    exit $rc' _ "$tmp" "$x0" "$y0" "$deg" "$gx" "$gy"
  rc=$?
  check "--pose-lcm: fgctl reaches the world goal $gx,$gy (exit 0, got $rc)" $rc
  grep -q '^p2os: r1 collisions 0 at goal yes' "$tmp/sim3.out"
  rc=$? # (before the message's $(grep): it would set $?)
  check "--pose-lcm: no collision, at the goal (emulator: $(grep collisions "$tmp/sim3.out"))" $rc
else
  echo "note: unshare -n unavailable: --pose-lcm not checked"
fi

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
