#!/usr/bin/env bash
# tests/e2e/trainer_cli.sh: trainer export and trainer eval from the command line.
set -u
cd "$(dirname "$0")/../.."
pass=0; fail=0
check() { if [ "$2" = 0 ]; then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL: $1"; fi; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

./trainer export rules/expert.fcl -o "$tmp/expert.c"; check "export exits 0" $?
grep -q 'const fz_engine_t nav_BG\|const fz_engine_t [a-z_]*_BG' "$tmp/expert.c"; check "export writes the BG engine" $?
cc -std=c11 -Wall -Wextra -Werror -Wconversion -I. -c "$tmp/expert.c" -o "$tmp/expert.o"; check "exported tables compile" $?
./trainer export "$tmp/missing.fcl" -o "$tmp/x.c" 2>"$tmp/err"; check "export of a missing file fails" "$([ $? -ne 0 ]; echo $?)"
[ ! -e "$tmp/x.c" ]; check "no output left behind" $?

./trainer eval --world open --seeds 2 --json >"$tmp/eval.json" 2>"$tmp/err"; check "eval exits 0" $?
python3 - "$tmp/eval.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
keys = {"runs", "successes", "collisions", "path_m", "shortest_m", "path_ratio", "time_s"}
assert set(d) >= {"worlds", "overall"}, d
w = d["worlds"][0]
assert w["world"] == "open" and keys <= set(w), w
assert keys <= set(d["overall"]) and "world" not in d["overall"]
assert w["runs"] == 2 and w["successes"] == 2 and w["collisions"] == 0, w
assert w["shortest_m"] > 0 and w["path_ratio"] >= 1.0, w
PY
check "eval JSON: keys, expert succeeds in the open world" $?

# --seed-base splits a run: seeds 1..3 at once give the same time as 1, 2, 3 apart.
t_all=$(./trainer eval --world open --seeds 3 --json 2>/dev/null | python3 -c "import json,sys; print('%.2f' % json.load(sys.stdin)['overall']['time_s'])")
t_parts=$(for b in 0 1 2; do ./trainer eval --world open --seeds 1 --seed-base $b --json 2>/dev/null; done | python3 -c "import json,sys; v=[json.loads(l)['overall']['time_s'] for l in sys.stdin]; print('%.2f' % (sum(v)/len(v)))")
[ "$t_all" = "$t_parts" ]; check "--seed-base splits a run into its seeds ($t_all vs $t_parts)" $?
./trainer eval --seed-base x >/dev/null 2>&1; check "bad --seed-base exits 2" "$([ $? -eq 2 ]; echo $?)"

./trainer eval --world crossing --seeds 1 --json >"$tmp/x.json" 2>/dev/null
python3 -c "import json,sys; d=json.load(open('$tmp/x.json')); assert d['worlds'][0]['runs']==4, d" ; check "a four-robot world counts four runs" $?
python3 - "$tmp/x.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
w = d["worlds"][0]
keys = {"runs", "successes", "collisions", "path_m", "shortest_m", "path_ratio", "time_s",
        "clearance_m"}
rs = w["robots"]
assert [r["robot"] for r in rs] == ["r1", "r2", "r3", "r4"], rs
assert [r["index"] for r in rs] == [0, 1, 2, 3], rs
for r in rs:
    assert keys <= set(r) and r["runs"] == 1, r
# The robots add up to the world; the means are the successes' means.
for k in ("runs", "successes", "collisions"):
    assert sum(r[k] for r in rs) == w[k], k
if w["successes"]:
    t = sum(r["time_s"] * r["successes"] for r in rs) / w["successes"]
    assert abs(t - w["time_s"]) < 0.02, (t, w["time_s"])
assert "robots" not in d["overall"]
PY
check "a four-robot world: per-robot records that add up to the world's" $?
./trainer eval --world head-on --seeds 2 --json 2>/dev/null | python3 -c "
import json, sys
w = json.load(sys.stdin)['worlds'][0]
assert len(w['robots']) == 2 and all(r['runs'] == 2 for r in w['robots']), w
assert sum(r['collisions'] for r in w['robots']) == w['collisions'], w"
check "head-on: two robots, two seeds each" $?
./trainer eval --world crossing --seeds 1 2>/dev/null | grep -c '^  r[1-4] ' | grep -qx 4
check "the text table has a row per robot under a multi-robot world" $?

# --frames: one run's frames, PNGs, every N steps and at the end; the scores unchanged.
./trainer eval --world open --seeds 2 --json --frames "$tmp/fr" --frame-every 50 >"$tmp/f.json" 2>"$tmp/err"
check "eval --frames exits 0" $?
n=$(ls "$tmp/fr/open" | grep -c '^frame-[0-9]\{5\}\.png$')
[ "$n" -ge 3 ] && [ "$(head -c 8 "$tmp/fr/open/frame-00000.png" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ]
check "frames are PNGs in DIR/WORLD ($n of them)" $?
./trainer eval --world open --seeds 1 --json --frame-every 10 --frames "$tmp/fr10" >/dev/null 2>&1
n10=$(ls "$tmp/fr10/open" | wc -l)
[ "$n10" -gt "$n" ]; check "a smaller --frame-every gives more frames ($n10 > $n)" $?
./trainer eval --world open --seeds 2 --json >"$tmp/nof.json" 2>/dev/null
cmp -s "$tmp/f.json" "$tmp/nof.json"; check "the scores are the same with and without frames" $?
: >"$tmp/afile"
./trainer eval --world open --seeds 1 --frames "$tmp/afile" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 1 ] && grep -q "afile:0: " "$tmp/err"; check "--frames on a file: exit 1, path:0: message" $?
# --png: the directory is made when missing; a file in its place is refused.
./trainer eval --world open --seeds 1 --json --png "$tmp/pics" >"$tmp/p.json" 2>"$tmp/err"
check "eval --png into a missing directory exits 0" $?
[ "$(head -c 8 "$tmp/pics/open.png" 2>/dev/null | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ]
check "--png made DIR/WORLD.png" $?
./trainer eval --world open --seeds 1 --png "$tmp/afile" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 1 ] && grep -q "afile:0: not a directory" "$tmp/err"; check "--png on a file: exit 1, path:0: message" $?
./trainer eval --frame-every 0 >/dev/null 2>&1; check "bad --frame-every exits 2" "$([ $? -eq 2 ]; echo $?)"

printf 'world bad\nbounds 5 5\nbox 1 1 0 1\n' >"$tmp/bad.world"
./trainer eval --world "$tmp/bad.world" >/dev/null 2>"$tmp/err"; rc=$?
check "bad world exits 1" "$([ $rc -eq 1 ]; echo $?)"
grep -q "^$tmp/bad.world:3: " "$tmp/err"; check "bad world message names file:line" $?
./trainer eval --seeds x >/dev/null 2>&1; check "bad option exits 2" "$([ $? -eq 2 ]; echo $?)"

# trainer eval's and trainer vote's options come from their tables
# (trainer_optab.h): one message shape, exit 2, what was expected.
said() { # WHAT ARGS...: exit 2 and exactly WHAT on stderr
  local what=$1; shift
  ./trainer "$@" >/dev/null 2>"$tmp/err"; local rc=$?
  [ $rc -eq 2 ] && [ "$(cat "$tmp/err")" = "$what" ]; local ok=$? # before the message's $(...)
  check "trainer $*: exit 2, '$what' (exit $rc, '$(head -c 200 "$tmp/err")')" $ok
}
said "trainer eval: --seeds 'x': expected a count from 1" eval --seeds x
said "trainer eval: --seeds '+5': expected a count from 1" eval --seeds +5
said "trainer eval: --seed-base '-1': expected an unsigned integer" eval --seed-base -1
said "trainer eval: --time-limit '0': expected seconds > 0" eval --time-limit 0
said "trainer eval: --time-limit 'inf': expected seconds > 0" eval --time-limit inf
said "trainer eval: --px-per-m '0.5': expected 1..1000" eval --px-per-m 0.5
said "trainer eval: --frame-every '1000001': expected 1..1000000 steps" eval --frame-every 1000001
said "trainer eval: --guard 'ON': expected on or off" eval --guard ON
said "trainer eval: --selector 'x': expected distance or bearing" eval --selector x
said "trainer eval: --sonar 'beam': expected exact or rays" eval --sonar beam
said "trainer eval: --jobs '65': expected 1..64 threads" eval --suite nav --jobs 65
said "trainer eval: --split 'tset': expected train, validation or test" eval --suite nav --split tset
said "trainer eval: --split, --family, --worlds, --jobs and --png-failures go with --suite; expected --suite NAME|FILE too" eval --worlds 3
said "trainer eval: unexpected argument 'open'" eval open
said "trainer vote: --base BG twice; expected each block once" vote --base BG --base BG -o "$tmp/v.fcl" rules/expert.fcl
./trainer eval --help >"$tmp/help"; rc=$?
[ $rc -eq 0 ] && grep -q -- '^  --world W          .* gen-SEED (a generated$' "$tmp/help" &&
  grep -q 'at most 10000 in$' "$tmp/help" && grep -q -- '^  --seeds N          simulations per world (5; 1 with --suite)' "$tmp/help" &&
  grep -q -- '^  --png-failures DIR pictures of each family.s first 3 failing worlds$' "$tmp/help"
check "trainer eval --help: every option from the table, with its default" $?
./trainer vote --help | grep -q -- '^  -o, --out F   the combined controller'; check "trainer vote --help from its table" $?
./trainer vote rules/expert.fcl --quiet -o "$tmp/v.fcl" && [ -s "$tmp/v.fcl" ]
check "trainer vote: the files before and after the options" $?

# generated worlds: gen:N and gen:A-B name gen-SEED worlds; one is a name too
./trainer eval --world gen:3 --world gen:7-8 --world gen-3 --seeds 1 --json >"$tmp/gen.json" 2>"$tmp/err"
check "eval --world gen:3 --world gen:7-8 --world gen-3 exits 0" $?
python3 - "$tmp/gen.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
names = [w["world"] for w in d["worlds"]]
assert names == ["gen-1", "gen-2", "gen-3", "gen-7", "gen-8", "gen-3"], names
assert d["worlds"][2] == d["worlds"][5], "the same seed, the same world, the same run"
assert d["overall"]["runs"] == 6
assert all(w["shortest_m"] > 7 for w in d["worlds"] if w["successes"] > 0)
PY
check "generated worlds: named by seed, in order, the same seed the same result" $?
./sim --write-world gen-7 -o "$tmp/g7.world" && ./trainer eval --world "$tmp/g7.world" --seeds 1 --json 2>/dev/null |
    python3 -c "import json,sys; w=json.load(sys.stdin)['worlds'][0]; g=json.load(open('$tmp/gen.json'))['worlds'][3]; sys.exit(0 if w==g else 1)"
check "sim --write-world gen-7 writes the world eval generates" $?
n=$(./trainer eval --world gen:100-169 --seeds 1 --json 2>/dev/null | python3 -c "import json,sys; print(len(json.load(sys.stdin)['worlds']))")
[ "$n" = 70 ]; check "more than 64 worlds in one eval ($n)" $?
for bad in gen:0 gen:5-2 gen:x gen: gen:1- gen:-3 gen:4294967296 gen:1-4294967296; do
    ./trainer eval --world "$bad" --seeds 1 >/dev/null 2>"$tmp/err"; rc=$?
    [ $rc -eq 2 ] && grep -q "trainer eval: --world '$bad': expected gen:N" "$tmp/err"
    check "--world $bad: exit 2 and the expected forms" $?
done
./trainer eval --world gen:0-10000 --seeds 1 >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] && grep -q "more than 10000 worlds" "$tmp/err"; check "more than 10000 worlds: exit 2" $?
./trainer --world gen-5 --episodes 3 --check-every 0 --eval-seeds 0 --quiet -o "$tmp/g5.fcl" >"$tmp/out" 2>&1 &&
    grep -q '^world gen-5$' "$tmp/g5.pop" && grep -q 'learned BG in gen-5' "$tmp/out"
check "trainer learns in a generated world, and the population names it" $?
./trainer --population "$tmp/g5.pop" --episodes 5 --eval-seeds 0 --quiet -o "$tmp/g5b.fcl" >/dev/null 2>&1
check "and resumes there" $?
# a range: every episode its own generated world, the same run after a resume
L="--learner td --check-every 0 --eval-seeds 0 --quiet"
./trainer --world gen:100000-199999 --episodes 60 $L -o "$tmp/gr.fcl" >/dev/null 2>&1 &&
    grep -q '^world gen:100000-199999$' "$tmp/gr.pop"
check "trainer --world gen:A-B learns, and the population names the range" $?
./trainer --world gen:100000-199999 --episodes 30 $L -o "$tmp/gr1.fcl" >/dev/null 2>&1 &&
    ./trainer --population "$tmp/gr1.pop" --episodes 60 --eval-seeds 0 --quiet -o "$tmp/gr2.fcl" >/dev/null 2>&1 &&
    cmp -s "$tmp/gr.fcl" "$tmp/gr2.fcl" && cmp -s "$tmp/gr.pop" "$tmp/gr2.pop"
check "a resumed gen:A-B run is the uninterrupted one, byte for byte" $?
./trainer --world gen-100000 --episodes 60 $L -o "$tmp/g1.fcl" >/dev/null 2>&1 &&
    ! cmp -s "$tmp/gr.fcl" "$tmp/g1.fcl"
check "a range is not its first world alone" $?
./trainer pitt --world gen:100-199 --steps 30000 --quiet -o "$tmp/gp.fcl" >"$tmp/out" 2>&1 &&
    grep -q 'pitt BG in gen:100-199' "$tmp/out"
check "trainer pitt takes a range too" $?
for bad in gen:5-2 gen:0 gen:x; do
    ./trainer --world "$bad" --episodes 3 -o "$tmp/x.fcl" >/dev/null 2>"$tmp/err"; rc=$?
    [ $rc -eq 2 ] && grep -q "trainer: --world '$bad': expected a world file, a built-in name, gen-SEED, or a range" "$tmp/err"
    check "trainer --world $bad: exit 2, the forms expected" $?
done
# a population file whose world line is a malformed range: its own line is named
ln=$(grep -n '^world gen:100000-199999$' "$tmp/gr1.pop" | cut -d: -f1)
sed 's/^world gen:100000-199999$/world gen:9-3/' "$tmp/gr1.pop" >"$tmp/badrange.pop"
./trainer --population "$tmp/badrange.pop" --eval-seeds 0 --quiet -o "$tmp/x.fcl" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 1 ] && [ -n "$ln" ] && grep -q "^$tmp/badrange.pop:$ln: world 'gen:9-3': not a range of generated worlds; expected gen:N" "$tmp/err"
check "a population file's malformed range: exit 1, the file's line named" $?
./trainer eval --world gen-01 --seeds 1 >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 1 ] && grep -q "gen-01" "$tmp/err"; check "gen-01 is no generated name (a missing file): exit 1" $?
./trainer --help | grep -q 'Exit codes'; check "help" $?

# The comparison the trainer ends with is on the suite's validation split
# (it chooses the run of --runs N): every family a row, no test world.
./trainer --episodes 2 --check-every 0 --eval-seeds 1 --quiet -o "$tmp/ev.fcl" >"$tmp/ev.out" 2>&1
rc=$?
rows=$(grep -cE '^(doors|posts|walls|corridors|traps|clutter|clutter-lm|head-on|junction|swap|overtake) ' "$tmp/ev.out")
[ $rc -eq 0 ] && grep -q "on the suite's validation split" "$tmp/ev.out" && [ "$rows" = 11 ] &&
  ! grep -qE '^(open|cluttered|narrow|u-trap|crossing) ' "$tmp/ev.out"
check "the closing comparison: the suite's validation split, 11 families (got $rows rows)" $?

echo "trainer-cli: $pass passed, $fail failed"
[ $fail -eq 0 ]
