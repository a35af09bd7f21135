#!/usr/bin/env bash
# tests/e2e/trainer_learn.sh: ./trainer learning from the command line:
# short runs of every base, determinism, resuming (mid-episode and between
# episodes), SIGINT/SIGTERM, parallel runs, bad input and write failures.
# No test asserts a time. TRAINER=path overrides ./trainer.
set -u
cd "$(dirname "$0")/../.."
T=${TRAINER:-./trainer}
pass=0; fail=0
check() { if [ "$2" = 0 ]; then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL: $1"; fi; }
is() { [ "$1" = "$2" ]; echo $?; }
block() { awk -v b=$1 '$1=="FUNCTION_BLOCK"{on=($2==b)} on' "$2"; }  # block NAME FILE
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
Q="--quiet --eval-seeds 0"

# ---- short runs of every base: complete files that others can load ----
for b in BG BL BR; do
  $T --base $b --episodes 4 --time-limit 20 $Q -o "$tmp/$b.fcl" >"$tmp/$b.out" 2>&1; rc=$?
  check "$b: a short run exits 0" "$(is $rc 0)"
  check "$b: writes the rules and the population" "$([ -s "$tmp/$b.fcl" ] && [ -s "$tmp/$b.pop" ]; echo $?)"
  check "$b: the file has BG, BL and BR" \
    "$(is "$(grep -c '^FUNCTION_BLOCK \(BG\|BL\|BR\)$' "$tmp/$b.fcl")" 3)"
  check "$b: the learned block has 81 rules" \
    "$(is "$(awk -v b=$b '$1=="FUNCTION_BLOCK"{on=($2==b)} on && /^ *RULE [0-9]+ :/{n++} END{print n}' "$tmp/$b.fcl")" 81)"
  $T eval --rules "$tmp/$b.fcl" --world open --seeds 1 --json >/dev/null 2>"$tmp/err"
  check "$b: trainer eval loads the file" $?
  printf 'Heading,Left,Front,Right\n10,1,2,0.5\n' | ./fgctl infer --rules "$tmp/$b.fcl" --base $b >/dev/null 2>&1
  check "$b: fgctl infer runs the learned block" $?
  grep -q "^base $b$" "$tmp/$b.pop"; check "$b: the population names its base" $?
done
grep -q '^learned BG in suite:doors,posts,clutter,clutter-lm,traps ' "$tmp/BG.out"
check "the summary names the base and the world (BG: the suite's train split by default)" $?
grep -q '^learned BL in train-bl ' "$tmp/BL.out"; check "BL's default world is train-bl" $?

# ---- determinism ----
$T --episodes 6 --time-limit 30 --seed 7 $Q -o "$tmp/d1.fcl" >/dev/null 2>&1
$T --episodes 6 --time-limit 30 --seed 7 $Q -o "$tmp/d2.fcl" >/dev/null 2>&1
$T --episodes 6 --time-limit 30 --seed 8 $Q -o "$tmp/d3.fcl" >/dev/null 2>&1
cmp -s "$tmp/d1.fcl" "$tmp/d2.fcl" && cmp -s "$tmp/d1.pop" "$tmp/d2.pop"
check "the same seed gives the same files, byte for byte" $?
! cmp -s "$tmp/d1.fcl" "$tmp/d3.fcl"; check "another seed gives other rules" $?

# ---- resume: in the middle of an episode, and between episodes ----
$T --episodes 6 --time-limit 30 --seed 7 $Q -o "$tmp/s.fcl" --stop-after 333 >/dev/null 2>"$tmp/err"; rc=$?
check "--stop-after exits 5" "$(is $rc 5)"
grep -q '^episode_start' "$tmp/s.pop"; check "stopped mid-episode: the episode's start is saved" $?
grep -q 'resume with' "$tmp/err"; check "the stop message says how to resume" $?
$T --population "$tmp/s.pop" $Q >/dev/null 2>"$tmp/err"; rc=$?
check "--population resumes (exit 0)" "$(is $rc 0)"
cmp -s "$tmp/s.fcl" "$tmp/d1.fcl" && cmp -s "$tmp/s.pop" "$tmp/d1.pop"
check "resumed mid-episode = uninterrupted" $?
# A run checks its rules at its last episode too, so the shorter run's end
# (3) must be a check of the longer one as well: --check-every 3 in both.
$T --episodes 6 --time-limit 30 --seed 7 --check-every 3 $Q -o "$tmp/u.fcl" >/dev/null 2>&1
$T --episodes 3 --time-limit 30 --seed 7 --check-every 3 $Q -o "$tmp/h.fcl" >/dev/null 2>&1
$T --population "$tmp/h.pop" --episodes 6 $Q -o "$tmp/h2.fcl" >/dev/null 2>&1
cmp -s "$tmp/h2.fcl" "$tmp/u.fcl" && cmp -s "$tmp/h2.pop" "$tmp/u.pop"
check "resumed between episodes with more --episodes = uninterrupted" $?

# ---- --check val: the whole controller on the validation worlds ----
$T --episodes 4 --time-limit 30 --seed 7 --check val --check-every 2 --check-episodes 1 \
   --quiet --eval-seeds 0 -o "$tmp/v.fcl" >"$tmp/v.out" 2>"$tmp/err"
check "--check val exits 0" $?
grep -q 'runs of the whole controller on the validation worlds' "$tmp/v.out"
check "--check val: the summary says what was checked" $?
grep -q '^check val$' "$tmp/v.pop"; check "--check val is saved in the population" $?
grep -q '^check suite$' "$tmp/u.pop"; check "BG's default check is saved as suite" $?
grep -q '^world suite:doors,posts,clutter,clutter-lm,traps$' "$tmp/u.pop"
check "BG's default world is saved as the suite's families" $?
$T --episodes 2 --time-limit 30 --seed 7 --check val --check-every 2 --check-episodes 1 $Q \
   -o "$tmp/v2.fcl" >/dev/null 2>&1
$T --population "$tmp/v2.pop" --episodes 4 $Q -o "$tmp/v3.fcl" >/dev/null 2>&1
cmp -s "$tmp/v3.fcl" "$tmp/v.fcl" && cmp -s "$tmp/v3.pop" "$tmp/v.pop"
check "--check val: resumed = uninterrupted" $?
$T --check nope $Q -o "$tmp/x.fcl" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] && grep -q -- "--check" "$tmp/err"; check "--check nope: exit 2, names the option" $?
sed 's/^check val$/check maybe/' "$tmp/v.pop" >"$tmp/bad.pop"
$T --population "$tmp/bad.pop" $Q -o "$tmp/x.fcl" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 1 ] && grep -q "bad.pop:[0-9]*: check 'maybe'" "$tmp/err"
check "a population with a bad check line: exit 1, file:line:" $?
# ---- --check suite: the whole controller on the suite's validation split ----
$T --episodes 4 --time-limit 30 --seed 7 --check suite --check-every 2 --check-episodes 1 \
   --quiet --eval-seeds 0 -o "$tmp/s.fcl" >"$tmp/s.out" 2>"$tmp/err"
check "--check suite exits 0" $?
grep -q "of 5 runs of the whole controller on the suite's validation split" "$tmp/s.out"
check "--check suite: the summary says what was checked (5 families, 1 world each)" $?
grep -q '^check suite$' "$tmp/s.pop"; check "--check suite is saved in the population" $?
$T --episodes 2 --time-limit 30 --seed 7 --check suite --check-every 2 --check-episodes 1 $Q \
   -o "$tmp/s2.fcl" >/dev/null 2>&1
$T --population "$tmp/s2.pop" --episodes 4 $Q -o "$tmp/s3.fcl" >/dev/null 2>&1
cmp -s "$tmp/s3.fcl" "$tmp/s.fcl" && cmp -s "$tmp/s3.pop" "$tmp/s.pop"
check "--check suite: resumed = uninterrupted" $?
# --runs with --check val: the validation checks choose, not the test-world evaluation.
# (From the expert's rules, seeds 4-6: on this build the test worlds would
# choose seed 4 and the validation worlds choose seed 6.)
$T --runs 3 --jobs 2 --keep-runs --episodes 4 --time-limit 30 --seed 4 --init rules/expert.fcl \
   --check val --check-every 2 --check-episodes 1 --quiet --eval-seeds 1 -o "$tmp/rv.fcl" \
   >"$tmp/rv.out" 2>&1
check "--runs 3 --check val exits 0" $?
best=""; bs=-1; br=""
for sd in 4 5 6; do
  s=$(sed -n 's/^best_successes \([0-9]*\).*/\1/p' "$tmp/rv-s$sd.pop")
  r=$(sed -n 's/^best_reward_q16 \(-*[0-9]*\).*/\1/p' "$tmp/rv-s$sd.pop")
  if [ -z "$best" ] || [ "$s" -gt "$bs" ] || { [ "$s" -eq "$bs" ] && [ "$r" -gt "$br" ]; }; then
    best=$sd; bs=$s; br=$r
  fi
done
cmp -s "$tmp/rv.fcl" "$tmp/rv-s$best.fcl"
check "--runs --check val writes the run with the best validation check (seed $best)" $?

# ---- signals: stop after the step, save both, exit 5 ----
for sig in INT TERM; do
  $T --episodes 10000000 --eval-seeds 0 -o "$tmp/sig.fcl" 2>"$tmp/sig.err" >/dev/null &
  pid=$!
  for i in $(seq 1 200); do [ -s "$tmp/sig.err" ] && break; sleep 0.1; done
  sleep 0.3
  kill -$sig $pid; wait $pid; rc=$?
  check "SIG$sig: exit 5" "$(is $rc 5)"
  check "SIG$sig: the rules and the population exist" "$([ -s "$tmp/sig.fcl" ] && [ -s "$tmp/sig.pop" ]; echo $?)"
  $T eval --rules "$tmp/sig.fcl" --world open --seeds 1 >/dev/null 2>&1
  check "SIG$sig: the rules load" $?
  done_eps=$(awk '$1=="episode"{print $2}' "$tmp/sig.pop")
  $T --population "$tmp/sig.pop" --episodes $((done_eps + 1)) $Q -o "$tmp/sig2.fcl" >/dev/null 2>&1
  check "SIG$sig: the population resumes" $?
  rm -f "$tmp/sig.fcl" "$tmp/sig.pop" "$tmp/sig.err"
done

# ---- the bucket brigade: saved, resumed byte for byte ----
B="--payment bucket --f-bid 0.01 --discount 0.8 --episodes 6 --time-limit 30 --seed 7"
$T $B $Q -o "$tmp/bb1.fcl" >/dev/null 2>&1
check "--payment bucket: exit 0" $?
grep -q '^payment bucket 0.8' "$tmp/bb1.pop"; check "--payment bucket: the population file records it and the discount" $?
$T $B $Q -o "$tmp/bb2.fcl" --stop-after 333 >/dev/null 2>&1
$T --population "$tmp/bb2.pop" $Q >/dev/null 2>&1
cmp -s "$tmp/bb1.fcl" "$tmp/bb2.fcl" && cmp -s "$tmp/bb1.pop" "$tmp/bb2.pop"
check "--payment bucket: resumed mid-episode = uninterrupted" $?
! cmp -s "$tmp/bb1.fcl" "$tmp/d1.fcl"; check "--payment bucket learns other rules than match_set" $?

# ---- --learner td: the TD learner's settings, overridable, saved, resumed ----
L="--learner td --episodes 5 --time-limit 20 --seed 5"
$T $L $Q -o "$tmp/td1.fcl" >/dev/null 2>&1
check "--learner td: exit 0" $?
pv() { awk -v k="$2" '$1==k{print $2}' "$1"; }
check "--learner td: the bucket brigade" "$(is "$(pv "$tmp/td1.pop" payment)" bucket)"
check "--learner td: f_bid 0.1" "$(is "$(awk '$1=="f_bid"{print $4}' "$tmp/td1.pop")" 0.0999999996)"
check "--learner td: every message in every niche (81 x 15)" "$(is "$(pv "$tmp/td1.pop" classifiers)" 1215)"
check "--learner td: k resolved to 15 in the file" "$(is "$(pv "$tmp/td1.pop" per_antecedent)" 15)"
check "--learner td: the optimistic initial strength 1/(0.1 (1 - 0.9))" \
  "$(is "$(pv "$tmp/td1.pop" initial_strength)" 100.000000)"
check "--learner td: no life tax" "$(is "$(pv "$tmp/td1.pop" life_tax)" 0)"
check "--learner td: no periodic GA" "$(is "$(pv "$tmp/td1.pop" n_gen)" 0)"
check "--learner td: no no-progress GA" "$(is "$(pv "$tmp/td1.pop" no_progress_steps)" 0)"
check "--learner td: the GA after collisions" "$(is "$(pv "$tmp/td1.pop" ga_after_collision)" 1)"
$T --learner td --time-limit 0.1 --stop-after 1 $Q -o "$tmp/td4.fcl" >/dev/null 2>&1
check "--learner td: BG's default is 4000 episodes" "$(is "$(pv "$tmp/td4.pop" episodes)" 4000)"
$T --learner td --base BL --time-limit 0.1 --stop-after 1 $Q -o "$tmp/td5.fcl" >/dev/null 2>&1
check "--learner td: BL's default is 5000 episodes" "$(is "$(pv "$tmp/td5.pop" episodes)" 5000)"
$T --payment bucket --f-bid 0.1 --initial-strength 100 --life-tax 0 -k 15 --n-gen 0 --no-progress 0 \
  --episodes 5 --time-limit 20 --seed 5 $Q -o "$tmp/tdo.fcl" >/dev/null 2>&1
cmp -s "$tmp/td1.fcl" "$tmp/tdo.fcl" && cmp -s "$tmp/td1.pop" "$tmp/tdo.pop"
check "--learner td = its options given one by one, byte for byte" $?
$T --learner td --init rules/expert.fcl --episodes 1 --time-limit 5 $Q -o "$tmp/tdi.fcl" >/dev/null 2>&1
check "--learner td --init: 3 of the 15 take the file's rule" "$(is "$(pv "$tmp/tdi.pop" seed_copies)" 3)"
$T --learner td --init rules/expert.fcl --seed-copies 15 --episodes 1 --time-limit 5 $Q -o "$tmp/tdj.fcl" >/dev/null 2>&1
check "--learner td --seed-copies 15: all of the 15" "$(is "$(pv "$tmp/tdj.pop" seed_copies)" 15)"
$T --learner td --init rules/expert.fcl --seed-copies 16 --episodes 1 $Q -o "$tmp/tdj.fcl" >/dev/null 2>"$tmp/err"
check "--learner td --seed-copies 16: more than the base's 15 messages, exit 2" "$(is $? 2)"
grep -q "expected at most k = 15" "$tmp/err"; check "--seed-copies: the message gives the resolved k" $?
$T --learner td -k 4 --discount 0.8 --life-tax 0.001 --episodes 2 --time-limit 5 $Q -o "$tmp/td2.fcl" >/dev/null 2>&1
check "--learner td -k 4: the option wins" "$(is "$(pv "$tmp/td2.pop" classifiers)" 324)"
check "--learner td --discount 0.8: the initial strength follows, 1/(0.1 (1 - 0.8)), up to 1/16" \
  "$(is "$(pv "$tmp/td2.pop" initial_strength)" 50.062500)"
check "--learner td --life-tax: the option wins" "$(is "$(awk '$1=="life_tax"{print $4}' "$tmp/td2.pop")" 0.00100000016)"
$T --learner td --initial-strength 7 --episodes 1 --time-limit 5 $Q -o "$tmp/td3.fcl" >/dev/null 2>&1
check "--learner td --initial-strength: the option wins" "$(is "$(pv "$tmp/td3.pop" initial_strength)" 7.000000)"
$T $L $Q -o "$tmp/td6.fcl" --stop-after 150 >/dev/null 2>&1
$T --population "$tmp/td6.pop" $Q >/dev/null 2>&1
cmp -s "$tmp/td1.fcl" "$tmp/td6.fcl" && cmp -s "$tmp/td1.pop" "$tmp/td6.pop"
check "--learner td: resumed mid-episode = uninterrupted" $?
$T --learner paper --episodes 6 --time-limit 30 --seed 7 $Q -o "$tmp/tp.fcl" >/dev/null 2>&1
cmp -s "$tmp/tp.fcl" "$tmp/d1.fcl" && cmp -s "$tmp/tp.pop" "$tmp/d1.pop"
check "--learner paper is the default" $?
$T --learner tdx $Q -o "$tmp/tdx.fcl" >/dev/null 2>"$tmp/err"; rc=$?
check "--learner tdx: exit 2" "$(is $rc 2)"
grep -q "expected paper or td" "$tmp/err"; check "--learner tdx: says what is expected" $?
$T --population "$tmp/td1.pop" --learner td $Q >/dev/null 2>"$tmp/err"; rc=$?
check "--learner with --population: refused (the file holds the settings)" "$(is $rc 2)"

# ---- --log: the learning log (TSV, one row per episode) ----
$T --episodes 7 --time-limit 20 --seed 3 $Q -o "$tmp/lg.fcl" --log "$tmp/lg.tsv" >/dev/null 2>&1
check "--log: exit 0" $?
check "--log: the header" "$(is "$(head -n 1 "$tmp/lg.tsv")" "$(printf 'episode\tsteps\treward\tsuccess\tcollision\tmean_strength')")"
check "--log: one row per episode" "$(is "$(tail -n +2 "$tmp/lg.tsv" | wc -l)" 7)"
awk -F'\t' 'NR>1 { n++; if (NF != 6 || $1 != n || $2 !~ /^[0-9]+$/ || $2 < 1 ||
    $3 !~ /^-?[0-9]+\.[0-9]+$/ || $4 !~ /^[01]$/ || $5 !~ /^[01]$/ || $4 + $5 > 1 ||
    $6 !~ /^-?[0-9]+\.[0-9]+$/) bad = 1; s += $2 }
    END { exit bad || n != 7 }' "$tmp/lg.tsv"
check "--log: every row parses (episode 1.., steps, reward, 0/1, 0/1, strength)" $?
steps=$(awk '$1=="total_steps"{print $2}' "$tmp/lg.pop")
check "--log: the steps add up to the run's" \
  "$(is "$(awk -F'\t' 'NR>1{s+=$2} END{print s}' "$tmp/lg.tsv")" "$steps")"
check "--log: the collisions add up to the run's" \
  "$(is "$(awk -F'\t' 'NR>1{s+=$5} END{print s}' "$tmp/lg.tsv")" "$(awk '$1=="collisions"{print $2}' "$tmp/lg.pop")")"
[ ! -e "$tmp/lg.tsv.tmp" ]; check "--log: no temporary file left" $?
$T --episodes 7 --time-limit 20 --seed 3 $Q -o "$tmp/lg2.fcl" --log "$tmp/lg2.tsv" >/dev/null 2>&1
cmp -s "$tmp/lg.tsv" "$tmp/lg2.tsv"; check "--log: the same seed gives the same log" $?
$T --runs 2 --jobs 2 --episodes 3 --time-limit 20 --seed 4 $Q -o "$tmp/lr.fcl" --log "$tmp/lr.tsv" >/dev/null 2>&1
check "--log --runs 2: FILE.S for each seed" \
  "$([ -s "$tmp/lr.tsv.4" ] && [ -s "$tmp/lr.tsv.5" ] && [ ! -e "$tmp/lr.tsv" ]; echo $?)"
check "--log --runs 2: each has its episodes" "$(is "$(cat "$tmp/lr.tsv.4" "$tmp/lr.tsv.5" | grep -vc '^episode')" 6)"
$T --episodes 10000000 --eval-seeds 0 -o "$tmp/ls.fcl" --log "$tmp/ls.tsv" 2>"$tmp/ls.err" >/dev/null &
pid=$!
for i in $(seq 1 200); do [ -s "$tmp/ls.err" ] && break; sleep 0.1; done
sleep 0.5
kill -INT $pid; wait $pid; rc=$?
check "--log, SIGINT: exit 5" "$(is $rc 5)"
check "--log, SIGINT: the log is renamed into place, no temporary file" \
  "$([ -s "$tmp/ls.tsv" ] && [ ! -e "$tmp/ls.tsv.tmp" ]; echo $?)"
check "--log, SIGINT: one row per completed episode" \
  "$(is "$(grep -vc '^episode' "$tmp/ls.tsv")" "$(awk '$1=="episode"{print $2}' "$tmp/ls.pop")")"
$T --episodes 2 --seed 9 $Q -o "$tmp/lx.fcl" --log "$tmp/nodir/l.tsv" >/dev/null 2>"$tmp/err"; rc=$?
check "--log into a missing directory: exit 3" "$(is $rc 3)"
grep -q "$tmp/nodir/l.tsv" "$tmp/err"; check "--log: the failure names the file" $?

# ---- --check-log: one row per check (a learning curve on validation worlds) ----
$T --episodes 5 --check-every 2 --check-episodes 1 --time-limit 20 --seed 3 --eval-seeds 0 \
   -o "$tmp/cl.fcl" --check-log "$tmp/cl.tsv" >"$tmp/cl.out" 2>/dev/null
check "--check-log: exit 0" $?
check "--check-log: the header" \
  "$(is "$(head -n 1 "$tmp/cl.tsv")" "$(printf 'episode\tsteps\tseconds\truns\tsuccesses\tcollisions\tkept')")"
check "--check-log: a row per check (episodes 2, 4 and the last, 5)" \
  "$(is "$(awk -F'\t' 'NR>1{printf "%s ", $1}' "$tmp/cl.tsv")" "2 4 5 ")"
awk -F'\t' 'NR>1 { if (NF != 7 || $2 !~ /^[0-9]+$/ || $3 !~ /^[0-9]+\.[0-9]+$/ || $4 != 5 ||
    $5 > $4 || $6 > $4 || $7 !~ /^[01]$/ || $2 <= last) bad = 1; last = $2 }
    NR == 2 && $7 != 1 { bad = 1 } END { exit bad }' "$tmp/cl.tsv"
check "--check-log: every row parses (5 runs: one world of each BG family; the first kept)" $?
best=$(sed -n 's/.*best checked: after episode \([0-9]*\), \([0-9]*\) of \([0-9]*\) runs.*/\1 \2 \3/p' "$tmp/cl.out")
check "--check-log: its last kept row is the check the summary names" \
  "$(is "$(awk -F'\t' 'NR>1 && $7==1 {r=$1" "$5" "$4} END{print r}' "$tmp/cl.tsv")" "$best")"
check "--check-log: the last row's steps are the run's" \
  "$(is "$(tail -n 1 "$tmp/cl.tsv" | cut -f2)" "$(awk '$1=="total_steps"{print $2}' "$tmp/cl.pop")")"
$T --episodes 5 --check-every 2 --check-episodes 1 --time-limit 20 --seed 3 --eval-seeds 0 \
   --quiet -o "$tmp/cl2.fcl" >/dev/null 2>&1
cmp -s "$tmp/cl.fcl" "$tmp/cl2.fcl" && cmp -s "$tmp/cl.pop" "$tmp/cl2.pop"
check "--check-log changes nothing learned" $?
$T --base BL --episodes 4 --check-every 2 --check-episodes 3 --time-limit 20 --seed 3 $Q \
   --runs 2 --jobs 2 -o "$tmp/cb.fcl" --check-log "$tmp/cb.tsv" >/dev/null 2>&1
check "--check-log --runs 2: FILE.S for each seed, train checks of 3 runs" \
  "$(is "$(cat "$tmp/cb.tsv.3" "$tmp/cb.tsv.4" | awk -F'\t' '$1!="episode"{printf "%s/%s ", $1, $4}')" "2/3 4/3 2/3 4/3 ")"
$T --episodes 2 --seed 9 $Q -o "$tmp/cx.fcl" --check-log "$tmp/nodir/c.tsv" >/dev/null 2>"$tmp/err"; rc=$?
check "--check-log into a missing directory: exit 3, the file named" \
  "$([ $rc = 3 ] && grep -q "$tmp/nodir/c.tsv" "$tmp/err"; echo $?)"

# ---- parallel runs ----
$T --runs 2 --jobs 2 --episodes 3 --time-limit 20 --seed 4 --eval-seeds 1 --keep-runs --quiet \
   -o "$tmp/p.fcl" >"$tmp/p.out" 2>"$tmp/err"; rc=$?
check "--runs 2 --jobs 2 exits 0" "$(is $rc 0)"
check "--runs prints each run's figures" "$(is "$(grep -cE '^[12] +[45] ' "$tmp/p.out")" 2)"
grep -q ' best$' "$tmp/p.out"; check "--runs marks the best" $?
{ cmp -s "$tmp/p.fcl" "$tmp/p-s4.fcl" || cmp -s "$tmp/p.fcl" "$tmp/p-s5.fcl"; }
check "the best run is written as OUT" $?
# make learned's claim: the same files whatever --jobs is (its suite checks
# included)
$T --runs 2 --jobs 1 --episodes 3 --time-limit 20 --seed 4 --eval-seeds 1 --keep-runs --quiet \
   -o "$tmp/p1.fcl" >/dev/null 2>&1
cmp -s "$tmp/p.fcl" "$tmp/p1.fcl" && cmp -s "$tmp/p-s5.fcl" "$tmp/p1-s5.fcl" &&
  cmp -s "$tmp/p.pop" "$tmp/p1.pop"
check "--runs 2: --jobs 1 writes the files --jobs 2 does, byte for byte" $?
$T --episodes 3 --time-limit 20 --seed 5 $Q -o "$tmp/one5.fcl" >/dev/null 2>&1
cmp -s "$tmp/one5.fcl" "$tmp/p-s5.fcl"; check "a run in --runs = the same seed alone" $?

# ---- --combine vote and trainer vote: the runs' medoid per antecedent ----
$T --runs 3 --jobs 2 --episodes 3 --time-limit 20 --seed 4 --combine vote --keep-runs $Q \
   -o "$tmp/cv.fcl" >"$tmp/cv.out" 2>"$tmp/err"; rc=$?
check "--runs 3 --combine vote exits 0" "$(is $rc 0)"
grep -q '^vote ' "$tmp/cv.out"; check "--combine vote adds a vote row to the runs' figures" $?
grep -q 'the rules written are the vote of the 3 runs' "$tmp/cv.out"
check "--combine vote says what it wrote" $?
$T vote --base BG --quiet -o "$tmp/cv2.fcl" "$tmp/cv-s4.fcl" "$tmp/cv-s5.fcl" "$tmp/cv-s6.fcl"
check "trainer vote exits 0" $?
cmp -s "$tmp/cv.fcl" "$tmp/cv2.fcl"; check "--combine vote = trainer vote of the kept runs, byte for byte" $?
! cmp -s "$tmp/cv.fcl" "$tmp/cv-s4.fcl" && ! cmp -s "$tmp/cv.fcl" "$tmp/cv-s5.fcl" && ! cmp -s "$tmp/cv.fcl" "$tmp/cv-s6.fcl"
check "the vote is none of the runs (short random runs disagree)" $?
# Every voted rule is one some run chose for that antecedent.
rules() { awk -v b=BG '$1=="FUNCTION_BLOCK"{on=($2==b)} on && /^ *RULE [0-9]+ :/' "$1" | sed 's/ *(\*.*//'; }
rules "$tmp/cv.fcl" >"$tmp/r.v"; rules "$tmp/cv-s4.fcl" >"$tmp/r.4"; rules "$tmp/cv-s5.fcl" >"$tmp/r.5"
rules "$tmp/cv-s6.fcl" >"$tmp/r.6"
check "every voted rule is one of the runs' rules for its antecedent" \
  "$(paste -d '|' "$tmp/r.v" "$tmp/r.4" "$tmp/r.5" "$tmp/r.6" | awk -F'|' '$1!=$2 && $1!=$3 && $1!=$4{n++} END{print n+0}' | grep -qx 0; echo $?)"
[ "$(block BL "$tmp/cv.fcl")" = "$(block BL "$tmp/cv-s4.fcl")" ]; check "--combine vote leaves the other blocks" $?
$T vote --quiet -o "$tmp/same.fcl" "$tmp/cv-s5.fcl" "$tmp/cv-s5.fcl" "$tmp/cv-s5.fcl"
cmp -s "$tmp/same.fcl" "$tmp/cv-s5.fcl"; check "the vote of one file three times is that file" $?
$T vote -o "$tmp/all.fcl" "$tmp/cv-s4.fcl" "$tmp/cv-s5.fcl" "$tmp/cv-s6.fcl" >"$tmp/vote.out"
check "trainer vote without --base votes every block" "$(is "$(grep -c 'rules differ from' "$tmp/vote.out")" 3)"
$T --combine vote --episodes 2 $Q -o "$tmp/x.fcl" >/dev/null 2>"$tmp/err"; rc=$?
check "--combine vote without --runs: exit 2" "$(is $rc 2)"
$T --combine mean --runs 2 --episodes 2 $Q -o "$tmp/x.fcl" >/dev/null 2>"$tmp/err"; rc=$?
check "--combine with a bad name: exit 2" "$(is $rc 2)"
grep -q "expected best or vote" "$tmp/err"; check "--combine: the message says what is expected" $?
$T vote "$tmp/cv-s4.fcl" >/dev/null 2>&1; check "trainer vote without -o: exit 2" "$(is $? 2)"
$T vote --base BG --base BG -o "$tmp/x.fcl" "$tmp/cv-s4.fcl" >/dev/null 2>&1
check "trainer vote --base twice: exit 2" "$(is $? 2)"
$T vote -o "$tmp/x.fcl" "$tmp/cv-s4.fcl" "$tmp/missing.fcl" >/dev/null 2>"$tmp/err"; rc=$?
check "trainer vote with a missing file: exit 1" "$(is $rc 1)"
grep -q "missing.fcl" "$tmp/err"; check "trainer vote: the message names the file" $?
$T vote --base XY -o "$tmp/x.fcl" "$tmp/cv-s4.fcl" >/dev/null 2>"$tmp/err"
check "trainer vote --base of no block: exit 1" "$(is $? 1)"
grep -q "no function block XY" "$tmp/err"; check "trainer vote: the message names the block" $?
$T vote --base BG -o "$tmp/x.fcl" "$tmp/cv-s4.fcl" rules/expert-2term.fcl >/dev/null 2>"$tmp/err"
check "trainer vote of blocks with other terms: exit 1" "$(is $? 1)"
grep -q "expert-2term.fcl: block BG has" "$tmp/err"; check "trainer vote: the message says which file differs" $?
$T vote -o "$tmp/nodir/x.fcl" "$tmp/cv-s4.fcl" >/dev/null 2>&1; check "trainer vote: a write failure exits 3" "$(is $? 3)"
$T vote --help | grep -q '^usage: trainer vote'; check "trainer vote --help" $?
# --into: the voted blocks go whole into another file, whatever the shape of its own
$T vote --base BL --quiet -o "$tmp/e2.fcl" rules/expert-2term.fcl   # that file, as the writer writes it
$T vote --base BG --into rules/expert-2term.fcl --quiet -o "$tmp/into.fcl" \
   "$tmp/cv-s4.fcl" "$tmp/cv-s5.fcl" "$tmp/cv-s6.fcl"
check "trainer vote --into exits 0" $?
[ "$(block BG "$tmp/into.fcl")" = "$(block BG "$tmp/cv.fcl")" ] &&
  [ "$(block BL "$tmp/into.fcl")" = "$(block BL "$tmp/e2.fcl")" ] &&
  [ "$(block BR "$tmp/into.fcl")" = "$(block BR "$tmp/e2.fcl")" ]
check "--into: the voted BG (81 rules, into a 24-rule BG), BL and BR from --into's file" $?
$T vote --base BG --into "$tmp/missing.fcl" -o "$tmp/x.fcl" "$tmp/cv-s4.fcl" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 1 ] && grep -q "trainer vote: --into: .*missing.fcl" "$tmp/err"
check "--into a missing file: exit 1, the file named" $?
awk '$1=="FUNCTION_BLOCK"{on=($2!="BR")} on' "$tmp/e2.fcl" >"$tmp/nobr.fcl"
$T vote --base BR --into "$tmp/nobr.fcl" -o "$tmp/x.fcl" "$tmp/cv-s4.fcl" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 1 ] && grep -q "no function block BR; expected every voted block" "$tmp/err" && [ ! -e "$tmp/x.fcl" ]
check "--into a file without a voted block: exit 1, nothing written" $?

# ---- --init: start from a file's block, keep its other blocks ----
# An abbreviated --base (getopt_long takes it) sets the base's defaults too.
$T --bas BR --episodes 1 --time-limit 10 $Q -o "$tmp/ab.fcl" >/dev/null 2>&1
grep -q '^base BR$' "$tmp/ab.pop"; check "--bas BR learns BR" $?
$T --base BL --init "$tmp/BG.fcl" --episodes 2 --time-limit 20 $Q -o "$tmp/i.fcl" >/dev/null 2>&1
check "--init exits 0" $?
[ "$(block BG "$tmp/i.fcl")" = "$(block BG "$tmp/BG.fcl")" ]
check "--init: the bases not learned come from the file" $?
$T --base BL --init "$tmp/BG.fcl" --scratch --episodes 2 --time-limit 20 $Q -o "$tmp/i2.fcl" >/dev/null 2>&1
check "--init --scratch exits 0" $?

# ---- bad command lines: exit 2 ----
for args in "--episodes x" "--base XX" "--frobnicate" "--p-mutation 2" "--jitter 1" \
            "--scratch" "--population $tmp/d1.pop --seed 3" "--sigma 1 --bid-noise 1" "extra" \
            "--payment brigade" "--discount 1.5"; do
  $T $args $Q -o "$tmp/never.fcl" >/dev/null 2>&1; rc=$?
  check "bad command line '$args' exits 2" "$(is $rc 2)"
done
[ ! -e "$tmp/never.fcl" ]; check "nothing written on a bad command line" $?
$T learn --help >"$tmp/help" 2>&1; rc=$?
check "learn --help exits 0" "$(is $rc 0)"
grep -q '5 stopped by a signal' "$tmp/help"; check "learn --help gives the exit codes" $?

# ---- bad input: exit 1, file:line ----
printf 'FUNCTION_BLOCK BG\nVAR_INPUT\n  Heading REAL;\nEND_VAR\n' >"$tmp/bad.fcl"
$T --init "$tmp/bad.fcl" $Q -o "$tmp/never.fcl" >/dev/null 2>"$tmp/err"; rc=$?
check "a bad --init file exits 1" "$(is $rc 1)"
grep -q "^$tmp/bad.fcl:3: " "$tmp/err"; check "its message is file:line" $?
$T --init "$tmp/missing.fcl" $Q -o "$tmp/never.fcl" >/dev/null 2>&1
check "a missing --init file exits 1" "$(is $? 1)"
sed '5s/.*/per_antecedent many/' "$tmp/d1.pop" >"$tmp/bad.pop"
$T --population "$tmp/bad.pop" $Q >/dev/null 2>"$tmp/err"; rc=$?
check "a bad population file exits 1" "$(is $rc 1)"
grep -q "^$tmp/bad.pop:5: " "$tmp/err"; check "its message is file:line" $?
printf 'world bad\nbounds 5 5\nbox 1 1 0 1\n' >"$tmp/bad.world"
$T --world "$tmp/bad.world" $Q -o "$tmp/never.fcl" >/dev/null 2>"$tmp/err"
check "a bad world exits 1" "$(is $? 1)"

# ---- a full disk: exit 3, the old files stay ----
mkdir -p "$tmp/full"
cp "$tmp/d1.fcl" "$tmp/full/x.fcl"; cp "$tmp/d1.pop" "$tmp/full/x.pop"
(trap '' XFSZ; ulimit -f 4; exec $T --episodes 2 --seed 9 $Q -o "$tmp/full/x.fcl") >/dev/null 2>"$tmp/err"
rc=$?
check "a write failure exits 3" "$(is $rc 3)"
grep -q "$tmp/full/x" "$tmp/err"; check "the write failure is reported with the file" $?
cmp -s "$tmp/full/x.fcl" "$tmp/d1.fcl" && cmp -s "$tmp/full/x.pop" "$tmp/d1.pop"
check "the old files are left in place" $?
check "no temporary files left behind" "$(is "$(ls -A "$tmp/full" | wc -l)" 2)"

# ---- --suite: every episode a train world of the base's suite families ----
$T --base BG --suite nav --episodes 30 --time-limit 30 $Q -o "$tmp/su1.fcl" >/dev/null 2>&1
check "--suite nav: BG learns, exit 0" "$(is $? 0)"
$T --base BG --suite nav --episodes 30 --time-limit 30 $Q -o "$tmp/su2.fcl" >/dev/null 2>&1
cmp -s "$tmp/su1.fcl" "$tmp/su2.fcl" && cmp -s "$tmp/su1.pop" "$tmp/su2.pop"
check "--suite: the same seed, the same files" $?
check "--suite nav, BG: the population names its families" \
  "$(is "$(grep '^world ' "$tmp/su1.pop")" "world suite:doors,posts,clutter,clutter-lm,traps")"
$T --base BL --suite single --episodes 2 --time-limit 20 $Q -o "$tmp/sul.fcl" >/dev/null 2>&1
check "--suite single, BL: walls, corridors, doors, traps" \
  "$(is "$(grep '^world ' "$tmp/sul.pop")" "world suite:walls,corridors,doors,traps")"
$T --population "$tmp/su1.pop" --episodes 40 $Q -o "$tmp/su3.fcl" >/dev/null 2>&1
check "--suite: a run resumes from its population" \
  "$(is "$(grep '^episodes ' "$tmp/su3.pop")" "episodes 40")"
for bad in "--suite nope" "--base BL --suite multi" "--suite nav --world open" "--world suite:lobby" \
           "--world suite:doors,doors" "--world suite:"; do
  # shellcheck disable=SC2086 # the words of $bad
  $T $bad --episodes 1 $Q -o "$tmp/subad.fcl" >/dev/null 2>&1
  check "refused with exit 2: $bad" "$(is $? 2)"
done
$T --world suite:lobby --episodes 1 $Q -o "$tmp/subad.fcl" >/dev/null 2>"$tmp/su.err"
grep -q "trainer: --world 'suite:lobby': expected suite:FAMILY,... with suite families" "$tmp/su.err"
check "--world suite:lobby: the message says what a suite spec is" $?
# self-play: a multi-robot family learns, the other robots driving
$T --world suite:swap --episodes 3 --time-limit 20 $Q -o "$tmp/sw.fcl" >"$tmp/sw.out" 2>&1
check "--world suite:swap: learns (self-play)" $?
grep -q '^world suite:swap$' "$tmp/sw.pop"; check "--world suite:swap: saved in the population" $?
$T --self-play --episodes 2 --time-limit 20 $Q -o "$tmp/sp.fcl" >/dev/null 2>&1
check "--self-play, BG: the suite's multi-robot families too" \
  "$(is "$(grep '^world ' "$tmp/sp.pop")" "world suite:doors,posts,clutter,clutter-lm,traps,head-on,junction,swap,overtake")"
$T --base BL --self-play --episodes 1 $Q -o "$tmp/spx.fcl" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] && grep -q -- "--self-play goes with --suite" "$tmp/err"
check "--self-play without --suite (BL): exit 2" $?

echo "trainer-learn: $pass passed, $fail failed"
[ $fail -eq 0 ]
