#!/usr/bin/env bash
# tests/e2e/labmate_drive.sh: fgctl drives the emulated Labmate over SLCAN
# on a pty (./sim --labmate, reached through its --link) to the goal of the
# labmate-lab world without a collision; the robot ends at rest, the PC
# leaves the nodes pre-operational and the channel closed.
set -u
source "$(dirname "$0")/labmate_lib.sh"

start_sim drive --link "$tmp/labmate-tty"
check "the pty is printed and linked" "$([ -n "$PTS" ] && [ "$(readlink "$tmp/labmate-tty")" = "$PTS" ]; echo $?)"
"$FGCTL" --hal labmate "slcan:$tmp/labmate-tty" --goal "$GOAL" --quiet 2>"$tmp/drive.fg" &
FG=$!
pids+=("$FG")
wait_exit "$FG" 1500
check "fgctl exits 0 (at the goal)" "$([ "$rc" -eq 0 ]; echo $?)"
check "fgctl says it reached the goal" "$(grep -q 'reached the goal' "$tmp/drive.fg"; echo $?)"
check "no link gaps on the way" "$(grep -q ' 0 link gaps' "$tmp/drive.fg"; echo $?)"
wait_for "$tmp/drive.err" 'adapter: channel closed' 50
check "fgctl closed the channel" $?
check "the nodes were left pre-operational" \
  "$(grep -q 'drive controller: operational -> pre-operational' "$tmp/drive.err"; echo $?)"
# "drive: at rest" is logged each time the wheels stop, mid-run too (the
# guard holding the robot): the one that counts comes after the channel
# closed (the robot may reach the goal at speed and ramp down after).
rest_after_close() {
  awk '/adapter: channel closed/ { c = 1 } c && /drive: at rest/ { f = 1 } END { exit !f }' "$tmp/drive.err"
}
# (Or before it, when the robot stood at the goal before fgctl closed: the
# wait then runs out, and the sim's final speed below says it is still.)
for _ in $(seq 50); do rest_after_close && break; sleep 0.1; done
grep -q 'drive: at rest' "$tmp/drive.err"
check "the robot came to rest" $?
stop_sim
check "sim exits 0 on SIGTERM" "$([ "$simrc" -eq 0 ]; echo $?)"
check "sim: no collision, at the goal" "$(grep -qx 'labmate: r1 collisions 0 at goal yes' "$tmp/drive.out"; echo $?)"
check "sim: the robot is still (below 1 cm/s)" "$(grep -qE 'speed 0\.00[0-9] m/s' "$tmp/drive.out"; echo $?)"
check "the link is removed" "$([ ! -e "$tmp/labmate-tty" ]; echo $?)"
[ "$fail" -eq 0 ] || { echo "--- fgctl"; cat "$tmp/drive.fg"; echo "--- sim"; cat "$tmp/drive.out" "$tmp/drive.err"; }
echo "labmate-drive: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
