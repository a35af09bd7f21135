#!/usr/bin/env bash
# tests/e2e/labmate_cli.sh: the command lines of the Labmate parts: help
# texts with exit codes, bad arguments (exit 2), bad input (exit 1), and
# the ways fgctl --hal labmate fails to reach a robot (exit 4) with the
# reason: no CAN in the kernel, not a serial device, an adapter that does
# not answer, a robot whose drive sends no heartbeat.
set -u
source "$(dirname "$0")/labmate_lib.sh"

"$SIM" labmate --help >"$tmp/h" 2>&1
check "sim labmate --help exits 0" $?
check "sim labmate --help has the exit codes" "$(grep -q '^Exit codes: 0 ' "$tmp/h"; echo $?)"
"$SIM" --world "$WORLD" --labmate r1 --help >"$tmp/h" 2>&1
check "sim --world W --labmate R --help exits 0" $?
"$SIM" --help >"$tmp/h" 2>&1
check "sim --help lists --labmate" "$(grep -q -- '--labmate ROBOT' "$tmp/h"; echo $?)"
"$SIM" --labmate r1 >/dev/null 2>"$tmp/e"
check "sim --labmate without a world exits 2" "$([ $? -eq 2 ]; echo $?)"
"$SIM" --world "$WORLD" --labmate r1 --seed x >/dev/null 2>"$tmp/e"
check "a bad --seed exits 2" "$([ $? -eq 2 ]; echo $?)"
"$SIM" --world "$WORLD" --labmate r1 --bogus 1 >/dev/null 2>"$tmp/e"
check "an unknown option exits 2" "$([ $? -eq 2 ]; echo $?)"
check "... named, then the usage" "$(head -n 1 "$tmp/e" | grep -qx "sim: labmate: unknown option '--bogus'" &&
  sed -n 2p "$tmp/e" | grep -q '^usage: sim --world FILE|NAME --labmate ROBOT'; echo $?)"
timeout 20 "$SIM" --world "$WORLD" --labmate r1 --seed 0x10 --time-limit 0.1 >/dev/null 2>"$tmp/e"
check "a seed is decimal digits: 0x10 exits 2" "$([ $? -eq 2 ]; echo $?)"
"$SIM" --world "$WORLD" --labmate r1 --goal-tol 0 >/dev/null 2>"$tmp/e"
check "a --goal-tol out of range exits 2, the number parser's message" "$([ $? -eq 2 ] &&
  grep -qx "sim: labmate: --goal-tol '0' is out of range; expected metres in 0.01..100" "$tmp/e"; echo $?)"
"$SIM" --world "$WORLD" --labmate r1 --time-limit >/dev/null 2>"$tmp/e"
check "an option without its value exits 2, said so" "$([ $? -eq 2 ] &&
  grep -qx 'sim: labmate: --time-limit needs a value' "$tmp/e"; echo $?)"
timeout 20 "$SIM" labmate r1 --world="$WORLD" --time-limit=0.3 --quiet >"$tmp/o" 2>"$tmp/e"
check "sim labmate ROBOT --world=W --time-limit=S: a run" "$([ $? -eq 0 ] &&
  grep -q '^labmate: r1 collisions 0 at goal no$' "$tmp/o"; echo $?)"
"$SIM" --world open --labmate r1 >/dev/null 2>"$tmp/e"
check "a Pioneer is not a Labmate: exit 1" "$([ $? -eq 1 ]; echo $?)"
check "... and says so" "$(grep -q 'is not a labmate' "$tmp/e"; echo $?)"
"$SIM" --world "$WORLD" --labmate nobody >/dev/null 2>"$tmp/e"
check "an unknown robot exits 1" "$([ $? -eq 1 ]; echo $?)"
"$SIM" --world "$tmp/none.world" --labmate r1 >/dev/null 2>"$tmp/e"
check "a missing world exits 1" "$([ $? -eq 1 ]; echo $?)"

"$FGCTL" --hal labmate --help >"$tmp/h" 2>&1
check "fgctl --hal labmate --help exits 0" $?
check "fgctl --help lists the labmate backend" "$(grep -q 'labmate slcan:DEV' "$tmp/h"; echo $?)"
check "fgctl --help has the exit codes" "$(grep -q 'Exit codes: 0 at the goal' "$tmp/h"; echo $?)"
"$FGCTL" --hal labmate --goal 1,0 2>"$tmp/e"
check "no device: exit 2" "$([ $? -eq 2 ]; echo $?)"
check "no device: says so" "$(grep -q 'no device: give slcan:' "$tmp/e"; echo $?)"
"$FGCTL" --hal labmate usb:/dev/x --goal 1,0 2>"$tmp/e"
check "an unknown transport: exit 2" "$([ $? -eq 2 ]; echo $?)"
"$FGCTL" --hal labmate slcan:/dev/x,bitrate=7 --goal 1,0 2>"$tmp/e"
check "a bad bitrate: exit 2" "$([ $? -eq 2 ]; echo $?)"

"$FGCTL" --hal labmate socketcan:can0 --goal 1,0 2>"$tmp/e"
check "socketcan:can0 here: exit 4" "$([ $? -eq 4 ]; echo $?)"
if ! python3 -c 'import socket; socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW)' 2>/dev/null; then
  check "a kernel without CAN: the message says so" \
    "$(grep -q 'no CAN support in this kernel (socket(PF_CAN) failed: ' "$tmp/e"; echo $?)"
fi
"$FGCTL" --hal labmate slcan:/dev/null --goal 1,0 2>"$tmp/e"
check "slcan:/dev/null: exit 4" "$([ $? -eq 4 ]; echo $?)"
check "slcan:/dev/null: not a serial device" "$(grep -q 'is not a serial device' "$tmp/e"; echo $?)"

# A pty with nobody behind it.
python3 -c 'import os, pty, sys, time
m, s = pty.openpty()
print(os.ttyname(s), flush=True)
time.sleep(60)' >"$tmp/mute" &
pids+=($!)
disown $! # killed at exit without a job notice
wait_for "$tmp/mute" '^/dev/' 50
"$FGCTL" --hal labmate "slcan:$(head -n 1 "$tmp/mute")" --goal 1,0 2>"$tmp/e"
check "a silent serial device: exit 4" "$([ $? -eq 4 ]; echo $?)"
check "a silent serial device: no answer from an adapter" \
  "$(grep -q 'no answer from an SLCAN adapter' "$tmp/e"; echo $?)"

# A robot whose drive is silent from the start.
start_sim nohb
kill -USR1 "$SIMPID"
wait_for "$tmp/nohb.err" "fault: the drive's heartbeat is dropped" 50
"$FGCTL" --hal labmate "slcan:$PTS" --goal 1,0 --quiet 2>"$tmp/e"
check "no drive heartbeat: exit 4" "$([ $? -eq 4 ]; echo $?)"
check "no drive heartbeat: says which node" \
  "$(grep -q 'did not come up.*no heartbeat from the drive controller (node 2)' "$tmp/e"; echo $?)"
stop_sim
check "the robot never moved" "$(grep -q 'collisions 0 at goal no' "$tmp/nohb.out" &&
  grep -q ' path 0.00 m' "$tmp/nohb.out"; echo $?)"

[ "$fail" -eq 0 ] || cat "$tmp/e"
echo "labmate-cli: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
