#!/usr/bin/env bash
# tests/e2e/labmate_adapter.sh: the emulated SLCAN adapter and drive of
# ./sim --labmate, spoken to directly over its pty as docs/labmate-can.md
# describes them (the answers table, the line rule, NMT reset
# communication): an empty line is not answered, F while closed is refused,
# S6 and O are accepted, O while open refused, F answered F00, a line with a
# LF inside is dropped whole (refused, not transmitted), a good frame is
# transmitted (z), reset communication sends the drive's boot-up.
set -u
source "$(dirname "$0")/labmate_lib.sh"

start_sim ad
exec 3<>"$PTS"
stty -F "$PTS" raw -echo 2>/dev/null
cat <&3 >"$tmp/ad.rx" &
pids+=($!)
mark=0
# send TEXT: write it, wait for the answers (0.4 s, and on a loaded machine
# up to 3 s for the first byte, then 0.3 s for the rest); $new is what came
# back since (CRs as newlines), $nbytes how many bytes that was.
send() {
  printf "$1" >&3
  sleep 0.4
  local size k
  for k in $(seq 26); do
    [ "$(stat -c %s "$tmp/ad.rx")" -gt "$mark" ] && { sleep 0.3; break; }
    sleep 0.1
  done
  size=$(stat -c %s "$tmp/ad.rx")
  nbytes=$((size - mark))
  new=$(tail -c +$((mark + 1)) "$tmp/ad.rx" | head -c "$nbytes" | tr '\r' '\n')
  mark=$size
}
bels() { printf '%s' "$new" | tr -cd '\a' | wc -c; }
has_line() { printf '%s\n' "$new" | tr -d '\a' | grep -qx "$1"; }

send '\r'
check "an empty line is not answered" "$([ "$nbytes" -eq 0 ]; echo $?)"
send 'F\r'
check "F while closed: BEL" "$([ "$(bels)" -eq 1 ]; echo $?)"
send 'S6\r'
check "S6 while closed: CR" "$([ "$nbytes" -eq 1 ] && [ "$(bels)" -eq 0 ]; echo $?)"
send 'O\r'
check "O: CR, and the nodes' heartbeats come" "$(has_line 't70317F'; echo $?)"
send 'O\r'
check "O while open: BEL" "$([ "$(bels)" -eq 1 ]; echo $?)"
send 'F\r'
check "F while open: F00" "$(has_line 'F00'; echo $?)"
send 't12\nt70110\r'
check "a LF inside a line: refused whole (BEL)" "$([ "$(bels)" -eq 1 ]; echo $?)"
check "a LF inside a line: nothing transmitted" "$(! has_line 'z'; echo $?)"
send 't701105\r'
check "a good frame: transmitted (z)" "$(has_line 'z'; echo $?)"
send 't00028202\r'
check "NMT reset communication to the drive: its boot-up" "$(has_line 't702100'; echo $?)"
exec 3>&-
stop_sim
check "sim exits 0" "$([ "$simrc" -eq 0 ]; echo $?)"

[ "$fail" -eq 0 ] || { echo "--- rx"; od -c "$tmp/ad.rx" | head -40; cat "$tmp/ad.err"; }
echo "labmate-adapter: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
