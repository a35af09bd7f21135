#!/usr/bin/env bash
# tests/e2e/suite_eval.sh: trainer eval --suite, the benchmark suite from the
# command line: a small fixed sample of the validation split as a regression
# check (the expert's successes may only go up), the figures' arithmetic,
# the same figures from one thread or two, pictures of failures, suite
# files, and refusals.
set -u
cd "$(dirname "$0")/../.."
pass=0; fail=0
check() { if [ "$2" = 0 ]; then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL: $1"; fi; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

# The sample: the first 3 validation worlds of every family, the expert.
# 23 of 60 runs succeeded when the suite landed: a floor of 20.
./trainer eval --suite nav --worlds 3 --jobs 2 --json >"$tmp/a.json" 2>"$tmp/err"
check "eval --suite nav exits 0" $?
python3 - "$tmp/a.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
assert d["suite"] == "nav" and d["split"] == "validation", d
fam = d["families"]
assert len(fam) == 11 and d["worlds"] == 33, (len(fam), d["worlds"])
names = [f["family"] for f in fam]
assert names[0] == "doors" and "clutter-lm" in names and names[-1] == "overtake", names
runs = 0
for f in fam:
    x = f["figures"]
    assert f["worlds"] == 3, f
    assert x["successes"] + x["collisions"] + x["timeouts"] == x["runs"], f
    assert x["wall_collisions"] + x["robot_collisions"] >= x["collisions"], f
    assert 0 <= x["clear_min_m"] <= x["clear_mean_m"] + 1e-9, f
    runs += x["runs"]
multi = {f["family"]: f["figures"]["runs"] for f in fam}
assert multi["head-on"] == 6 and multi["overtake"] == 6 and 6 <= multi["junction"] <= 12, multi
assert 12 <= multi["swap"] <= 24 and multi["doors"] == 3, multi
o = d["overall"]
assert o["runs"] == runs == 60, (o["runs"], runs)
assert o["successes"] >= 20, o
# one robot alone never touches another robot
for f in fam:
    if f["family"] in ("doors", "posts", "walls", "corridors", "traps", "clutter", "clutter-lm"):
        assert f["figures"]["robot_collisions"] == 0, f
PY
check "the sample: 11 families, 60 runs, figures that add up, expert >= 20 successes" $?

./trainer eval --suite nav --worlds 3 --jobs 1 --json >"$tmp/b.json" 2>/dev/null
cmp -s "$tmp/a.json" "$tmp/b.json"; check "one thread and two give the same figures" $?

./trainer eval --suite nav --worlds 3 --jobs 2 >"$tmp/table" 2>"$tmp/progress"
grep -q '^suite nav, validation split (seeds from 1000001)' "$tmp/table" && grep -q '^overall ' "$tmp/table" &&
  grep -q '^swap ' "$tmp/table" && grep -q '33/33 worlds scored' "$tmp/progress"
check "the table names the suite and split; progress on stderr" $?

./trainer eval --suite single --split test --worlds 1 --json >"$tmp/t.json" 2>"$tmp/err"
python3 -c "import json,sys; d=json.load(open('$tmp/t.json')); assert d['split']=='test' and len(d['families'])==7, d" &&
  grep -q 'the test split is for reporting: choose nothing on it' "$tmp/err"
check "the test split: scored, and said to be for reporting only" $?

./trainer eval --suite nav --family swap --family head-on --worlds 2 --paper --png-failures "$tmp/png" --json >"$tmp/p.json" 2>/dev/null
n_png=$(ls "$tmp/png" 2>/dev/null | grep -c '\.png$')
python3 - "$tmp/p.json" "$n_png" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
assert [f["family"] for f in d["families"]] == ["head-on", "swap"], d
assert d["pictures"] == int(sys.argv[2]) and d["pictures"] >= 1, (d["pictures"], sys.argv[2])
assert d["pictures"] <= 2 * 3
PY
check "--family picks families in suite order; --png-failures draws failing worlds ($n_png)" $?
ls "$tmp/png" | grep -qE '^(swap|head-on)-10000[0-9]{2}\.png$'; check "pictures are named FAMILY-SEED.png" $?

printf '# two families\nsuite tiny\nfamily posts validation 2 test 1\nfamily junction validation 1\n' >"$tmp/tiny.suite"
./trainer eval --suite "$tmp/tiny.suite" --json >"$tmp/s.json" 2>/dev/null
python3 -c "
import json; d=json.load(open('$tmp/s.json'))
assert d['suite']=='tiny' and [f['worlds'] for f in d['families']]==[2,1], d" ; check "a suite file: its families and counts" $?

printf 'suite bad\nfamily posts valdation 2\n' >"$tmp/bad.suite"
./trainer eval --suite "$tmp/bad.suite" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 1 ] && grep -q "$tmp/bad.suite:2: expected train, validation or test, not 'valdation'" "$tmp/err"
check "a bad suite file: exit 1, file:line and what was expected" $?

# Thin posts: the paper's three rays miss what the exact beam sees (20
# validation worlds, the guard off so that the sonar model alone counts:
# 13 and 18 successes).
succ() { ./trainer eval --guard off --sonar "$1" --suite nav --family posts --worlds 20 --json 2>/dev/null |
         python3 -c "import json,sys; print(json.load(sys.stdin)['overall']['successes'])"; }
rays=$(succ rays); exact=$(succ exact)
[ -n "$rays" ] && [ -n "$exact" ] && [ "$exact" -ge $((rays + 3)) ]
check "--sonar: the exact beam passes thin posts more often than 3 rays ($exact vs $rays of 20)" $?

# --first K skips K worlds of each family: worlds 1 and 2 scored apart add
# up to the two scored together.
runs() { ./trainer eval --suite nav --family head-on --json "$@" 2>/dev/null |
         python3 -c "import json,sys; o=json.load(sys.stdin)['overall']; print(o['runs'], o['successes'])"; }
read -r r2 s2 < <(runs --worlds 2); read -r ra sa < <(runs --worlds 1); read -r rb sb < <(runs --worlds 1 --first 1)
[ -n "$r2" ] && [ "$r2" = $((ra + rb)) ] && [ "$s2" = $((sa + sb)) ] && [ "$ra" = 2 ]
check "--first 1 --worlds 1 is the second world ($r2 = $ra + $rb runs)" $?

refuse() { # ARGS... : exit 2 with a message naming what was expected
  ./trainer eval "$@" >/dev/null 2>"$tmp/err"; local rc=$?
  [ $rc -eq 2 ] && grep -q 'expected' "$tmp/err"
  check "trainer eval $*: exit 2, what was expected" $?
}
refuse --suite navv
refuse --suite nav --split tset
refuse --suite nav --family dors
refuse --suite single --family swap
refuse --suite nav --worlds 0
refuse --suite nav --jobs 0
refuse --suite nav --first x
refuse --split test
refuse --suite nav --world open
refuse --suite nav --png "$tmp/x"
refuse --suite "$tmp/no-such.suite"
refuse --sonar beam

./sim --write-world traps-2000001 -o "$tmp/t.world" && ./sim --check-world "$tmp/t.world" | grep -q 'ok: world traps-2000001'
check "a suite world by name in ./sim" $?
./trainer eval --help | grep -q -- '--png-failures DIR'; check "help names the suite options" $?

echo "suite-eval: $pass passed, $fail failed"
[ $fail -eq 0 ]
