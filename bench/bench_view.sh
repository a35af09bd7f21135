#!/usr/bin/env bash
# bench/bench_view.sh: the live viewer's update rate with 8 robots (issue 20
# asks for 10 Hz at least): ./sim serve in real time at 10 Hz on swap-2
# (8 robots), 8 fgctl clients, ./sim view, and a client of the page's
# event stream that counts the updates it gets in BENCH_VIEW_SECONDS (10),
# with their size; then the same in lockstep at --pace 4 (40 steps a
# second). Inside a private network namespace. Prints figures; asserts
# nothing about them.
set -u
cd "$(dirname "$0")/.."
# A private network namespace of its own (tools/in-netns: only lo, with
# a multicast route for udpm).
if [ -z "${FGCTL_IN_NETNS:-}" ]; then
  exec env FGCTL_IN_NETNS=1 tools/in-netns bash "$0" "$@"
fi
URL="udpm://239.255.76.67:7667?ttl=0"
secs=${BENCH_VIEW_SECONDS:-10}
tmp=$(mktemp -d); trap 'kill $(jobs -p) 2>/dev/null; wait 2>/dev/null; rm -rf "$tmp"' EXIT
robots=$(./sim --write-world swap-2 -o - | awk '$1 == "robot" {print $2}')
run() { # label, sim serve options
  local label=$1; shift
  ./sim view --lcm "$URL" --port 7668 --quiet 2>"$tmp/view.err" &
  local view=$!
  for i in $(seq 1 100); do curl -s --max-time 1 http://127.0.0.1:7668/ >/dev/null && break; sleep 0.05; done
  ./sim serve --world swap-2 --max-time 600 --quiet --lcm "$URL" "$@" >/dev/null 2>&1 &
  local srv=$!
  local pids=()
  for r in $robots; do ./fgctl --hal sim --robot "$r" --lcm "$URL" --quiet 2>/dev/null & pids+=($!); done
  sleep 2
  curl -s -N --max-time "$secs" http://127.0.0.1:7668/events >"$tmp/events" 2>/dev/null
  local n bytes
  n=$(grep -c '^data: ' "$tmp/events")
  bytes=$(grep '^data: ' "$tmp/events" | awk '{s += length($0)} END {print (NR ? int(s / NR) : 0)}')
  local states
  states=$(grep '^data: ' "$tmp/events" | tail -1 | grep -o '"state":{' | wc -l)
  echo "$label: $n updates in $secs s = $(awk -v n="$n" -v s="$secs" 'BEGIN {printf "%.1f", n / s}') Hz to the page, $(echo $robots | wc -w) robots ($states with a controller state), $bytes bytes an update"
  kill "${pids[@]}" $srv $view 2>/dev/null; wait 2>/dev/null
}
run "real time, 10 Hz"
run "lockstep --pace 4" --lockstep --pace 4
