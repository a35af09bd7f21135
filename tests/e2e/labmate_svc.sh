#!/usr/bin/env bash
# tests/e2e/labmate_svc.sh: the services every backend has (hal/svc), on
# the emulated Labmate over SLCAN on a pty:
#   - --log FILE records the run: it decodes, one description, a frame per
#     step and a command per frame, the robot named;
#   - --pose-lcm CHANNEL: one fix of the robot's world pose at the start
#     over LCM udpm and the goal in the world frame (8.8,3.5, not the
#     odometry frame's 7.6,0): fgctl reaches it, carried by the odometry.
# The whole script runs in a private network namespace (unshare -n, TTL 0:
# nothing leaves the machine). No check is on a duration.
set -u
cd "$(dirname "$0")/../.."
[ -n "${FGCTL_IN_NETNS:-}" ] || FGCTL_IN_NETNS=1 exec tools/in-netns bash "$0" "$@"
URL="udpm://239.255.76.67:7667?ttl=0"
source tests/e2e/labmate_lib.sh
source tests/e2e/svc_lib.sh
LOGREAD=build/tests/test_svc

# 1. --log
start_sim log
start_fgctl log --log "$tmp/run.lcmlog"
wait_exit "$FG" 1500
check "--log: fgctl exits 0 (at the goal)" "$([ "$rc" -eq 0 ]; echo $?)"
stop_sim
log_check "--log" "$tmp/run.lcmlog" labmate # the Labmate's description names no instance

# 2. --pose-lcm: the fix once the nodes are up (fgctl waits for it).
start_sim pose
"$FGCTL" --hal labmate "slcan:$PTS" --goal 8.8,3.5 --quiet --pose-lcm CAMERA_POSE --lcm "$URL" \
  2>"$tmp/pose.fg" &
FG=$!
pids+=("$FG")
wait_for "$tmp/pose.err" 'pre-operational -> operational' 100
check "--pose-lcm: the PC started the nodes" $?
sleep 1
"$LOGREAD" --publish-pose "$URL" CAMERA_POSE 1.2 3.5 0 1 0.1
wait_exit "$FG" 1500
check "--pose-lcm: fgctl reaches the world goal 8.8,3.5 (exit 0, got $rc)" "$([ "$rc" -eq 0 ]; echo $?)"
stop_sim
check "--pose-lcm: no collision, at the goal" \
  "$(grep -qx 'labmate: r1 collisions 0 at goal yes' "$tmp/pose.out"; echo $?)"
[ "$fail" -eq 0 ] || { echo "--- fgctl"; cat "$tmp/log.fg" "$tmp/pose.fg"; echo "--- sim"; cat "$tmp/pose.out"; }
echo "labmate-svc: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
