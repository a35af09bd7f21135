#!/usr/bin/env bash
# tests/e2e/sim_lcm_svc.sh: the services every backend has (hal/svc), on
# the simulator's robot client (fgctl --hal sim) against ./sim serve over
# LCM udpm, in lockstep, inside a private network namespace (unshare -n):
#   - --log FILE records the run: it decodes, one description, a frame per
#     step and a command per frame, the robot named;
#   - --pose-lcm CHANNEL: one fix of the start pose in a frame shifted from
#     the world's, and the goal in that frame: the robot reaches the
#     world's goal only if its pose came from the fix.
set -u
cd "$(dirname "$0")/../.."
[ -n "${FGCTL_IN_NETNS:-}" ] || FGCTL_IN_NETNS=1 exec tools/in-netns bash "$0" "$@"
URL="udpm://239.255.76.67:7667?ttl=0"
LOGREAD=build/tests/test_svc
source tests/e2e/svc_lib.sh
pass=0; fail=0
check() { # name, condition result
  if [ "$2" = 0 ]; then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL: $1"; fi
}
tmp=$(mktemp -d); trap 'kill $(jobs -p) 2>/dev/null; rm -rf "$tmp"' EXIT

# 1. --log
timeout 120 ./sim serve --world open --lockstep --quit-when-done --max-time 200 --lcm "$URL" \
  >"$tmp/srv.out" 2>"$tmp/srv.err" &
srv=$!
timeout 120 ./fgctl --hal sim --robot r1 --lcm "$URL" --quiet --log "$tmp/run.lcmlog" 2>"$tmp/cli.err"
check "--log: the client reaches the goal (exit 0)" $?
wait $srv
check "--log: the server exits 0" $?
log_check "--log" "$tmp/run.lcmlog" r1

# 2. --pose-lcm: a localiser whose frame is the world's shifted 5 m west
# (one fix of the start pose in it, published once the client waits for
# it: the robot does not move before); the goal given in that frame too.
# Reaching the world's goal means the pose came from the fix: the
# server's own frames would take the robot to (4, 9) instead.
read -r x0 y0 deg gx gy < <(./sim --write-world open | awk '$1 == "robot" && $2 == "r1" { print $4, $5, $6, $8, $9 }')
timeout 120 ./sim serve --world open --lockstep --max-time 120 --lcm "$URL" \
  >"$tmp/srv2.out" 2>"$tmp/srv2.err" &
srv=$!
timeout 120 ./fgctl --hal sim --robot r1 --lcm "$URL" --quiet --pose-lcm CAMERA_POSE \
  --goal "$((gx - 5)),$gy" 2>"$tmp/cli2.err" &
cli=$!
sleep 1
"$LOGREAD" --publish-pose "$URL" CAMERA_POSE "$((x0 - 5))" "$y0" "$deg" 1 0.1
wait $cli
check "--pose-lcm: the client reaches its goal (exit 0)" $?
kill -TERM $srv 2>/dev/null; wait $srv
awk -v gx="$gx" -v gy="$gy" '/^robot r1/ { split($0, a, "final \\("); split(a[2], b, ", ");
  exit !((b[1] - gx)^2 + (b[2] - gy)^2 < 0.3^2) }' "$tmp/srv2.out"
rc=$?
check "--pose-lcm: the robot ends at the world's goal ($gx, $gy): $(grep '^robot r1' "$tmp/srv2.out")" $rc
grep -q '^robot r1 .* collisions 0,' "$tmp/srv2.out"
check "--pose-lcm: no collision" $?
[ "$fail" -eq 0 ] || { echo "--- fgctl"; cat "$tmp/cli.err" "$tmp/cli2.err"; echo "--- server"; cat "$tmp/srv2.out"; }
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
