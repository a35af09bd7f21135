#!/usr/bin/env bash
# tests/e2e/p2os_cli.sh: the command lines of ./sim --p2os and fgctl --hal
# p2os: --help texts with their exit codes, bad arguments, a short run to
# --time-limit. Prints "N passed, M failed".
set -u
cd "$(dirname "$0")/../.."
pass=0; fail=0
check() { # name, status
  if [ "$2" = 0 ]; then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL: $1"; fi
}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

./sim --p2os --help >"$tmp/h1"; rc=$?
[ "$rc" = 0 ] && grep -q 'Exit codes: 0 ok' "$tmp/h1" && grep -q -- '--p2os-tcp PORT' "$tmp/h1"
check "sim --p2os --help: exit 0, options and exit codes" $?
./sim p2os --help >"$tmp/h2"; rc=$?
[ "$rc" = 0 ] && cmp -s "$tmp/h1" "$tmp/h2"
check "sim p2os --help: the same text" $?
./sim --help | grep -q 'sim --world FILE|NAME --p2os ROBOT'
check "sim --help lists --p2os" $?

./sim --world open --p2os nosuch >/dev/null 2>"$tmp/e"; rc=$?
[ "$rc" = 1 ] && grep -q "world open has no robot 'nosuch'; it has: r1" "$tmp/e"
check "an unknown robot: exit 1, the robots listed" $?
./sim --p2os r1 >/dev/null 2>"$tmp/e"; rc=$?
[ "$rc" = 2 ] && grep -q 'no --world' "$tmp/e"
check "no world: exit 2" $?
./sim --world open --p2os >/dev/null 2>"$tmp/e"; rc=$?
[ "$rc" = 2 ]; check "--p2os without a robot: exit 2" $?
./sim --world open --p2os r1 --p2os-tcp 99999 >/dev/null 2>"$tmp/e"; rc=$?
[ "$rc" = 2 ]; check "a port out of range: exit 2" $?
./sim --world open --p2os r1 --subclass p9zz >/dev/null 2>"$tmp/e"; rc=$?
[ "$rc" = 2 ] && grep -q "unknown subclass 'p9zz'" "$tmp/e"
check "an unknown subclass: exit 2" $?
./sim --world open --p2os r1 --frobnicate 1 >/dev/null 2>"$tmp/e"; rc=$?
[ "$rc" = 2 ]; check "an unknown option: exit 2" $?
./sim --world /nonexistent/w.txt --p2os r1 >/dev/null 2>"$tmp/e"; rc=$?
[ "$rc" = 1 ]; check "a world that does not load: exit 1" $?
./sim --world open --p2os r1 --dt x >/dev/null 2>"$tmp/e"; rc=$?
[ "$rc" = 2 ] && grep -qx "sim: p2os: --dt 'x' is not a number; expected 0.01..1 s" "$tmp/e"
check "a --dt that is not a number: exit 2, the number parser's message" $?
timeout 20 ./sim --world open --p2os r1 --seed 1e3 --time-limit 0.1 >/dev/null 2>"$tmp/e"; rc=$?
[ "$rc" = 2 ] && grep -q "^sim: p2os: --seed '1e3' is not a number" "$tmp/e"
check "a seed is decimal digits: exit 2" $?
./sim --world open --p2os r1 --watchdog >/dev/null 2>"$tmp/e"; rc=$?
[ "$rc" = 2 ] && grep -qx "sim: p2os: --watchdog needs a value" "$tmp/e"
check "an option without its value: exit 2, said so" $?
./sim --world open --p2os r1 extra >/dev/null 2>"$tmp/e"; rc=$?
[ "$rc" = 2 ] && grep -q "^sim: p2os: unexpected 'extra'" "$tmp/e"
check "a stray argument: exit 2" $?

# A short run to the time limit, nobody connecting.
timeout 20 ./sim --world open --p2os r1 --subclass p3dx --time-limit 0.5 >"$tmp/o" 2>"$tmp/e"; rc=$?
[ "$rc" = 0 ] && grep -Eq '^p2os: robot r1 on /dev/pts/[0-9]+$' "$tmp/o" &&
  grep -q '^p2os: r1 goal in the start frame 11.314,0.000 (world goal 9.00,9.00)$' "$tmp/o" &&
  grep -q '^p2os: r1 collisions 0 at goal no .* 0 information packets, 0 connections)$' "$tmp/o"
check "a run to --time-limit: the pty, the goal, the summary" $?

# getopt_long's forms: --opt=VALUE, and sim p2os with the robot as an option.
timeout 20 ./sim p2os --world=open --p2os=r1 --time-limit=0.3 --seed=2 >"$tmp/o" 2>"$tmp/e"; rc=$?
[ "$rc" = 0 ] && grep -Eq '^p2os: robot r1 on /dev/pts/[0-9]+$' "$tmp/o" &&
  grep -q '^p2os: r1 collisions 0 at goal no ' "$tmp/o"
check "sim p2os --world=W --p2os=R --time-limit=S: a run" $?

./fgctl --hal p2os --help >"$tmp/f"; rc=$?
[ "$rc" = 0 ] && grep -q 'p2os DEVICE' "$tmp/f" && grep -q 'tcp:HOST:PORT' "$tmp/f"
check "fgctl --hal p2os --help: exit 0, the backend listed" $?
build/tests/test_svc --help >/dev/null; rc=$?
[ "$rc" = 0 ]; check "the log reader's --help" $?

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
