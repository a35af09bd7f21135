#!/usr/bin/env bash
# tests/e2e/labmate_noise.sh: the Labmate over SLCAN on a pty when the
# adapter's line carries noise (./sim --labmate --inject, --refuse-f); see
# docs/labmate-can.md, "The line rule" and "The status poll":
#   1. forged-lf: "t12 LF t70217F CR" every 0.25 s (a forged pre-operational
#      heartbeat of the drive behind a LF) is dropped whole: the robot drives
#      on, no emergency stop
#   2. extra-status: an extra F20 after every F answer and an unprompted one
#      between polls are not believed: no error-passive stop
#   3. --refuse-f 1: the F at open is refused once; polling goes on, so a
#      later error passive (SIGUSR2) still stops the robot: exit 4
#   4. bumper: with the front bumper pressed from the start the robot stays,
#      and fgctl's progress line gives the goal's true distance (7.60 m),
#      not 0.00
set -u
source "$(dirname "$0")/labmate_lib.sh"

# Let fgctl drive for a few seconds under the noise, then SIGINT (exit 5).
drive_a_while() { # tag
  wait_for "$tmp/$1.err" "the PC's heartbeat is here" 100 && sleep 4
  kill -INT "$FG"
  wait_exit "$FG" 300
}

# 1. A LF in the middle of a line.
start_sim lf --inject forged-lf
start_fgctl lf
drive_a_while lf
check "forged-lf: fgctl drove until SIGINT (exit 5)" "$([ "$rc" -eq 5 ]; echo $?)"
check "forged-lf: no emergency stop" \
  "$(! grep -q 'emergency stop from the PC' "$tmp/lf.err"; echo $?)"
stop_sim
check "forged-lf: the robot moved" "$(grep -qE 'path [1-9][0-9]*\.[0-9]+ m' "$tmp/lf.out"; echo $?)"

# 2. Status lines nobody asked for.
start_sim st --inject extra-status
start_fgctl st
drive_a_while st
check "extra-status: fgctl drove until SIGINT (exit 5)" "$([ "$rc" -eq 5 ]; echo $?)"
check "extra-status: no emergency stop" \
  "$(! grep -q 'emergency stop from the PC' "$tmp/st.err"; echo $?)"
check "extra-status: fgctl did not see error passive" \
  "$(! grep -q 'error passive' "$tmp/st.fg"; echo $?)"
stop_sim

# 3. One refused F, then error passive.
start_sim rf --refuse-f 1
start_fgctl rf
wait_for "$tmp/rf.err" "the PC's heartbeat is here" 100 && sleep 2
kill -USR2 "$SIMPID"
wait_exit "$FG" 600
check "refused F at open, later error passive: fgctl exits 4" "$([ "$rc" -eq 4 ]; echo $?)"
check "refused F at open, later error passive: fgctl names it" \
  "$(grep -q 'CAN error passive' "$tmp/rf.fg"; echo $?)"
check "refused F at open, later error passive: the drive got the emergency stop" \
  "$(grep -q 'drive: emergency stop from the PC' "$tmp/rf.err"; echo $?)"
stop_sim

# 4. A bumper pressed from the start.
start_sim bp --inject bumper
"$FGCTL" --hal labmate "slcan:$PTS" --goal "$GOAL" --time-limit 3 2>"$tmp/bp.fg" &
FG=$!
pids+=("$FG")
wait_exit "$FG" 300
check "bumper: fgctl stops at its time limit (exit 6)" "$([ "$rc" -eq 6 ]; echo $?)"
check "bumper: the progress line shows the goal 7.60 m away" \
  "$(tr '\r' '\n' <"$tmp/bp.fg" | grep -qE 'goal +7\.60 m'; echo $?)"
stop_sim

if [ "$fail" -ne 0 ]; then
  for t in lf st rf bp; do echo "--- $t"; cat "$tmp/$t.fg" "$tmp/$t.out" "$tmp/$t.err"; done
fi
echo "labmate-noise: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
