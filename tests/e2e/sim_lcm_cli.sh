#!/usr/bin/env bash
# tests/e2e/sim_lcm_cli.sh: the command lines of ./sim serve and
# fgctl --hal sim: --help, bad options and bad input give a clear message
# and the documented exit code. Run inside a private network namespace
# (unshare -n) since some cases open udpm.
set -u
cd "$(dirname "$0")/../.."
if [ -z "${FGCTL_IN_NETNS:-}" ]; then
  exec unshare -n env FGCTL_IN_NETNS=1 bash "$0" "$@"
fi
if [ "$(ip -o link | wc -l)" -ne 1 ]; then echo "not in a private network namespace"; exit 1; fi
ip link set lo up && ip route add 224.0.0.0/4 dev lo || { echo "cannot set up lo"; exit 1; }
URL="udpm://239.255.76.67:7667?ttl=0"

pass=0; fail=0
check() { # name, condition result
  if [ "$2" = 0 ]; then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL: $1"; fi
}
code() { # expected exit code, command...: 0 when the command exits with it
  local want=$1; shift
  "$@" >"$tmp/out" 2>"$tmp/err"
  [ $? -eq "$want" ]
}
tmp=$(mktemp -d); trap 'kill $(jobs -p) 2>/dev/null; rm -rf "$tmp"' EXIT

code 0 ./sim serve --help; check "sim serve --help exits 0" $?
grep -q '^Exit codes: 0 done' "$tmp/out"; check "sim serve --help documents the exit codes" $?
./sim --help | grep -q 'sim serve --world'; check "sim --help lists serve" $?
code 2 ./sim serve; check "no --world: 2" $?
grep -q 'no --world' "$tmp/err"; check "no --world: message" $?
code 2 ./sim serve --world open --rate 0; check "--rate 0: 2" $?
code 2 ./sim serve --world open --seed -1; check "--seed -1: 2" $?
code 2 ./sim serve --world open --session 'a b'; check "bad --session: 2" $?
code 2 ./sim serve --world open --max-time; check "--max-time without a value: 2" $?
code 2 ./sim serve --world open --bogus 1; check "unknown option: 2" $?
code 2 ./sim serve --world open --timeout 2 --drop-after 1; check "drop-after < timeout: 2" $?
printf 'world x\nbounds 10 10\nrobot r1 pioneer2dx 1 1 0 goal 99 9\n' >"$tmp/bad.world"
code 1 ./sim serve --world "$tmp/bad.world" --lcm "$URL"; check "bad world: 1" $?
grep -q "bad.world:3: " "$tmp/err"; check "bad world: file:line message" $?
code 1 ./sim serve --world "$tmp/none.world"; check "missing world file: 1" $?
code 3 ./sim serve --world open --lcm 'bogus://x'; check "bad LCM URL: 3" $?
grep -q "cannot open LCM URL 'bogus://x'" "$tmp/err"; check "bad LCM URL: message" $?

code 0 ./fgctl --hal sim --help; check "fgctl --hal sim --help exits 0" $?
grep -q 'sim \[SESSION\]' "$tmp/out"; check "fgctl --help describes the sim backend" $?
code 2 ./fgctl --hal sim --lcm "$URL"; check "fgctl without --robot: 2" $?
grep -q 'no robot' "$tmp/err"; check "fgctl without --robot: message" $?
code 2 ./fgctl --hal sim --robot 'a b' --lcm "$URL"; check "fgctl bad robot name: 2" $?
code 2 ./fgctl --hal sim 'bad session' --robot r1 --lcm "$URL"; check "fgctl bad session: 2" $?
code 2 ./fgctl --hal sim --robot r1 --baud 9600 --lcm "$URL"; check "fgctl --baud for sim: 2" $?
# fgctl's numbers (host/io/num.h): the whole word a finite number, in range.
for ok in "--goal 4.5,-1" "--goal -1e1,0x10" "--rate 0.5" "--rate 1000" "--time-limit 0" \
          "--time-limit 1e3" "--baud 9600"; do
  code 2 ./fgctl --hal nosuch $ok && grep -q 'no such backend' "$tmp/err"
  check "fgctl $ok: taken (then the unknown backend: 2)" $?
done
for bad in "--goal 1" "--goal 1,x" "--goal 1,2,3" "--goal ,1" "--goal inf,0" "--goal 0,nan" \
           "--rate 0.4" "--rate 1001" "--rate x" "--time-limit -1" "--time-limit inf" \
           "--baud 0" "--baud 96x" "--baud +9600" "--baud 99999999999999999999"; do
  set -- $bad
  code 2 ./fgctl --hal nosuch "$1" "$2" && grep -q "^fgctl: $1 '$2': expected " "$tmp/err"
  check "fgctl $bad: 2, what was expected" $?
done
code 2 ./fgctl --hal nosuch --goal ' 1,2' && grep -q "^fgctl: --goal ' 1,2': expected X,Y" "$tmp/err"
check "fgctl --goal ' 1,2': 2 (no space before a number)" $?

# A robot the world does not have: named, with the robots it has.
timeout 30 ./sim serve --world open --lcm "$URL" --max-time 20 --quiet >/dev/null 2>&1 &
srv=$!
code 4 timeout 20 ./fgctl --hal sim --robot r9 --lcm "$URL" --quiet
check "fgctl unknown robot: 4" $?
grep -q "has no robot 'r9'; its robots: r1" "$tmp/err"; check "fgctl unknown robot: message" $?
# Another session than the one running: said so.
code 4 timeout 20 ./fgctl --hal sim other --robot r1 --lcm "$URL" --quiet
check "fgctl wrong session: 4" $?
grep -q "one of session '.*' is running, not 'other'" "$tmp/err"; check "fgctl wrong session: message" $?
kill -INT $srv; wait $srv
check "SIGINT: the server exits 0" $?

echo "sim_lcm_cli: $pass passed, $fail failed"
[ $fail -eq 0 ]
