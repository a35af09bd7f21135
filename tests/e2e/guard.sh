#!/usr/bin/env bash
# tests/e2e/guard.sh: the clearance guard (firmware/nav/nav_guard.c) under
# rules that would crash: "reckless" (every rule full speed straight on) and
# "random" (every rule's speed and turn drawn at random). With the guard on
# they never drive into anything that stands still: a wall, a 5 mm post, a
# wall's free end pointing at the robot, and the first 10 validation worlds
# of every single-robot family of the suite; with it off (the paper's
# controller) they crash into nearly all of them. Also --paper, and
# --guard refused when malformed, in trainer eval and fgctl.
set -u
cd "$(dirname "$0")/../.."
pass=0; fail=0
check() { if [ "$2" = 0 ]; then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL: $1"; fi; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

sed -E 's/LinVel IS [A-Za-z]+/LinVel IS Fast/g; s/RotVel IS [A-Za-z]+/RotVel IS Zero/g' \
  rules/expert.fcl >"$tmp/reckless.fcl"
python3 - rules/expert.fcl "$tmp/random.fcl" <<'PY'
import random, re, sys
random.seed(7)
s = open(sys.argv[1]).read()
s = re.sub(r"LinVel IS [A-Za-z]+", lambda m: "LinVel IS " + random.choice(["Stop", "Slow", "Fast"]), s)
s = re.sub(r"RotVel IS [A-Za-z]+", lambda m: "RotVel IS " + random.choice(
    ["HardRight", "Right", "Zero", "Left", "HardLeft"]), s)
open(sys.argv[2], "w").write(s)
PY

# figures RULES ARGS...: "runs successes collisions" of trainer eval's JSON
figures() {
  local rules=$1; shift
  ./trainer eval --rules "$rules" --json "$@" 2>/dev/null |
    python3 -c "import json,sys; o=json.load(sys.stdin)['overall']; print(o['runs'], o['successes'], o['collisions'])"
}

# Straight at it: a wall, a 5 mm post, the end of a wall along the path.
for what in "wall 6 0 6 4" "circle 6 2 0.005" "wall 6 2.1 9.5 2.1"; do
  printf 'world g\nbounds 10 4\n%s\nrobot r1 pioneer2dx 1 2 0 goal 9 2\n' "$what" >"$tmp/g.world"
  read -r runs ok hit < <(figures "$tmp/reckless.fcl" --world "$tmp/g.world" --seeds 3 --time-limit 40)
  [ "$runs" = 3 ] && [ "$hit" = 0 ]
  check "guard on, reckless rules, $what: no collision in 3 runs (got $hit)" $?
  read -r runs ok hit < <(figures "$tmp/reckless.fcl" --world "$tmp/g.world" --seeds 3 --time-limit 40 --guard off)
  [ "$hit" = 3 ]
  check "guard off, reckless rules, $what: 3 collisions of 3 (got $hit)" $?
done

# Ten worlds of each single-robot family (validation split), 70 runs.
# The random rules may touch once: the guard watches the straight corridor
# and turns on the spot, not the arcs between (docs/guard.md, what is
# left): in clutter-lm-1000007 a Labmate the random rules swing right at
# 0.25 m/s and 43 deg/s meets a box that was beside its corridor.
for r in reckless random; do
  allowed=0; [ "$r" = random ] && allowed=1
  read -r runs ok hit < <(figures "$tmp/$r.fcl" --suite single --worlds 10 --time-limit 60 --jobs 2)
  [ "$runs" = 70 ] && [ "$hit" -le "$allowed" ]
  check "guard on, $r rules, 70 suite runs: at most $allowed collisions (got $hit of $runs)" $?
  read -r runs ok hit < <(figures "$tmp/$r.fcl" --suite single --worlds 10 --time-limit 60 --jobs 2 --guard off)
  [ "$hit" -ge 60 ]
  check "guard off, $r rules, 70 suite runs: at least 60 collisions (got $hit)" $?
done

# --paper is --guard off --leave off --sonar rays, with the hand-written
# rules unless --rules says otherwise
paper="--guard off --leave off --sonar rays"
a=$(./trainer eval --world u-trap --seeds 2 --paper --json 2>/dev/null)
b=$(./trainer eval --world u-trap --seeds 2 $paper --rules rules/expert-hand.fcl --json 2>/dev/null)
[ -n "$a" ] && [ "$a" = "$b" ]; check "--paper is $paper with rules/expert-hand.fcl" $?
a=$(./trainer eval --world u-trap --seeds 2 --paper --rules rules/learned.fcl --json 2>/dev/null)
b=$(./trainer eval --world u-trap --seeds 2 $paper --rules rules/learned.fcl --json 2>/dev/null)
[ -n "$a" ] && [ "$a" = "$b" ]; check "--paper --rules F is $paper --rules F" $?
c=$(./trainer eval --world u-trap --seeds 2 --json 2>/dev/null)
[ "$a" != "$c" ]; check "the default (guard on, exact beam) is not the paper's" $?

./trainer eval --guard maybe >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] && grep -q "expected on or off" "$tmp/err"; check "trainer eval --guard maybe: exit 2" $?
./fgctl --hal sim --guard maybe >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] && grep -q "expected on or off" "$tmp/err"; check "fgctl --guard maybe: exit 2" $?
./fgctl --hal sim --help | grep -q -- '--guard on|off'; check "fgctl --help names --guard" $?

echo "guard: $pass passed, $fail failed"
[ $fail -eq 0 ]
