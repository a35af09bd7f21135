#!/usr/bin/env bash
# tests/e2e/trainer_pitt.sh: ./trainer pitt (the Pittsburgh-style GA) from
# the command line: short runs write a controller that trainer eval and
# fgctl infer load and a log with the documented header; determinism (also
# over --jobs); the step budget; --help; bad options exit 2; bad input
# exits 1 with file:line:; a write failure exits 3; SIGINT/SIGTERM save and
# exit 5. No test asserts a time. TRAINER=path overrides ./trainer.
set -u
cd "$(dirname "$0")/../.."
T=${TRAINER:-./trainer}
pass=0; fail=0
check() { if [ "$2" = 0 ]; then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL: $1"; fi; }
is() { [ "$1" = "$2" ]; echo $?; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
S="--population 4 --episodes-per-eval 1 --quiet"

# ---- a short run of every base: a complete controller and the log ----
for b in BG BL BR; do
  $T pitt --base $b --generations 2 $S -o "$tmp/$b.fcl" --log "$tmp/$b.tsv" >"$tmp/$b.out" 2>"$tmp/$b.err"; rc=$?
  check "$b: a short run exits 0" "$(is $rc 0)"
  check "$b: the file has BG, BL and BR" \
    "$(is "$(grep -c '^FUNCTION_BLOCK \(BG\|BL\|BR\)$' "$tmp/$b.fcl")" 3)"
  check "$b: the learned block has 81 rules, one per antecedent" \
    "$(is "$(awk -v b=$b '$1=="FUNCTION_BLOCK"{on=($2==b)} on && /^ *RULE [0-9]+ :/{n++} END{print n}' "$tmp/$b.fcl")" 81)"
  $T eval --rules "$tmp/$b.fcl" --world open --seeds 1 >/dev/null 2>"$tmp/err"
  check "$b: trainer eval --rules accepts the file" $?
  printf 'Heading,Left,Front,Right\n10,1,2,0.5\n' | ./fgctl infer --rules "$tmp/$b.fcl" --base $b >/dev/null 2>&1
  check "$b: fgctl infer runs the learned block" $?
  check "$b: the log's header" \
    "$(is "$(head -n 1 "$tmp/$b.tsv")" "$(printf 'generation\tsteps\tbest_fitness\tmean_fitness\tbest_successes')")"
  check "$b: one row per generation" "$(is "$(wc -l <"$tmp/$b.tsv")" 3)"
  awk -F'\t' 'NR>1 { if (NF != 5 || $1 != NR-1 || $2+0 <= prev || $5 > 1) bad=1; prev=$2+0 } END { exit bad }' "$tmp/$b.tsv"
  check "$b: rows are well formed (generation, rising steps, successes of E)" $?
  check "$b: --quiet: nothing on stderr" "$(is "$(wc -c <"$tmp/$b.err")" 0)"
done
grep -q '^pitt BG in train-bg (seed 1): 2 generations' "$tmp/BG.out"; check "the summary names the base, world, seed" $?
grep -q '^FUNCTION_BLOCK' "$tmp/BG.fcl" && ! cmp -s "$tmp/BG.fcl" rules/expert.fcl
check "the learned rules are not the expert file" $?

# ---- defaults: the output name; the progress line ----
TA=$(cd "$(dirname "$T")" && pwd)/$(basename "$T")
(mkdir -p "$tmp/def" && cd "$tmp/def" && "$TA" pitt --generations 1 --population 3 --episodes-per-eval 1 >/dev/null 2>err)
check "without -o the file is pitt-BG.fcl" "$([ -s "$tmp/def/pitt-BG.fcl" ]; echo $?)"
grep -q 'generation' "$tmp/def/err"; check "the progress line is on stderr" $?

# ---- determinism ----
$T pitt --generations 2 --seed 7 $S -o "$tmp/d1.fcl" --log "$tmp/d1.tsv" >/dev/null 2>&1
$T pitt --generations 2 --seed 7 $S -o "$tmp/d2.fcl" --log "$tmp/d2.tsv" >/dev/null 2>&1
$T pitt --generations 2 --seed 7 $S --jobs 2 -o "$tmp/d3.fcl" --log "$tmp/d3.tsv" >/dev/null 2>&1
$T pitt --generations 2 --seed 8 $S -o "$tmp/d4.fcl" >/dev/null 2>&1
cmp -s "$tmp/d1.fcl" "$tmp/d2.fcl" && cmp -s "$tmp/d1.tsv" "$tmp/d2.tsv"
check "the same seed gives the same files, byte for byte" $?
cmp -s "$tmp/d1.fcl" "$tmp/d3.fcl" && cmp -s "$tmp/d1.tsv" "$tmp/d3.tsv"
check "--jobs 2 gives the same files as --jobs 1" $?
! cmp -s "$tmp/d1.fcl" "$tmp/d4.fcl"; check "another seed gives other rules" $?

# ---- the step budget ----
g2=$(awk -F'\t' 'NR==3{print $2}' "$tmp/d1.tsv")   # steps after 2 generations
g1=$(awk -F'\t' 'NR==2{print $2}' "$tmp/d1.tsv")
n=$(( g1 + (g2 - g1) / 2 ))
$T pitt --steps $n --seed 7 $S -o "$tmp/b.fcl" --log "$tmp/b.tsv" >"$tmp/b.out" 2>&1; rc=$?
check "--steps: exits 0" "$(is $rc 0)"
check "--steps N: the generation that would pass N is not used" "$(is "$(wc -l <"$tmp/b.tsv")" 2)"
check "--steps N: the steps counted are at most N" "$([ "$(awk -F'\t' 'END{print $2}' "$tmp/b.tsv")" -le $n ]; echo $?)"
$T pitt --steps 10 $S -o "$tmp/tiny.fcl" >/dev/null 2>"$tmp/err"; rc=$?
check "a budget below one generation still writes a file (exit 0)" "$(is $rc 0)"
grep -q 'no generation was evaluated' "$tmp/err"; check "and says so" $?

# ---- help and usage ----
$T pitt --help >"$tmp/help"; check "pitt --help exits 0" $?
for o in --base --world --seed --steps --generations --population --episodes-per-eval --init --out --log --jobs --quiet; do
  grep -q -- "$o" "$tmp/help" || { check "--help lists $o" 1; }
done
grep -q '5 stopped by a signal' "$tmp/help"; check "pitt --help gives the exit codes" $?
$T --help | grep -q 'trainer pitt'; check "trainer --help lists pitt" $?
for bad in "--base XX" "--population 1" "--population many" "--steps 0" "--steps 5 --generations 2" \
           "--episodes-per-eval 0" "--p-mutation 2" "--elite 4" "--jobs 0" "--bogus" "extra" "--seed"; do
  $T pitt $S $bad -o "$tmp/never.fcl" >/dev/null 2>"$tmp/err"; rc=$?
  check "pitt $bad exits 2" "$(is $rc 2)"
done
check "bad options write nothing" "$([ ! -e "$tmp/never.fcl" ]; echo $?)"

# ---- bad input: exit 1, file:line ----
printf 'FUNCTION_BLOCK BG\nVAR_INPUT\n  Heading REAL;\nEND_VAR\n' >"$tmp/bad.fcl"
$T pitt --init "$tmp/bad.fcl" $S -o "$tmp/never.fcl" >/dev/null 2>"$tmp/err"; rc=$?
check "a bad --init file exits 1" "$(is $rc 1)"
grep -q "^$tmp/bad.fcl:3: " "$tmp/err"; check "its message is file:line:" $?
$T pitt --init "$tmp/missing.fcl" $S -o "$tmp/never.fcl" >/dev/null 2>&1
check "a missing --init file exits 1" "$(is $? 1)"
printf 'world bad\nbounds 5 5\nbox 1 1 0 1\n' >"$tmp/bad.world"
$T pitt --world "$tmp/bad.world" $S -o "$tmp/never.fcl" >/dev/null 2>"$tmp/err"
check "a bad world exits 1" "$(is $? 1)"
grep -q "^$tmp/bad.world:[0-9]*: " "$tmp/err"; check "its message is file:line:" $?
$T pitt --init rules/expert.fcl --generations 1 $S -o "$tmp/init.fcl" >/dev/null 2>&1
check "--init with a good file runs" $?
cmp -s <(awk '$1=="FUNCTION_BLOCK"{on=($2=="BL")} on' "$tmp/init.fcl") \
       <(awk '$1=="FUNCTION_BLOCK"{on=($2=="BL")} on' "$tmp/BG.fcl")
check "the bases not learned come from the rule file" $?

# ---- a full disk: exit 3, the old file stays ----
mkdir -p "$tmp/full"
cp "$tmp/d1.fcl" "$tmp/full/x.fcl"
(trap '' XFSZ; ulimit -f 4; exec $T pitt --generations 1 --seed 9 $S -o "$tmp/full/x.fcl") >/dev/null 2>"$tmp/err"
rc=$?
check "a write failure exits 3" "$(is $rc 3)"
grep -q "$tmp/full/x" "$tmp/err"; check "the write failure is reported with the file" $?
cmp -s "$tmp/full/x.fcl" "$tmp/d1.fcl"; check "the old file is left in place" $?
check "no temporary files left behind" "$(is "$(ls -A "$tmp/full" | wc -l)" 1)"

# ---- signals: stop, save the best so far, exit 5 ----
for sig in INT TERM; do
  $T pitt --generations 100000 --population 4 --episodes-per-eval 1 -o "$tmp/sig.fcl" \
     --log "$tmp/sig.tsv" 2>"$tmp/sig.err" >/dev/null &
  pid=$!
  for i in $(seq 1 200); do [ -s "$tmp/sig.tsv" ] && break; sleep 0.1; done
  kill -$sig $pid; wait $pid; rc=$?
  check "SIG$sig: exits 5" "$(is $rc 5)"
  grep -q '^FUNCTION_BLOCK BG' "$tmp/sig.fcl"; check "SIG$sig: the rules are saved" $?
  grep -q 'stopped BG' "$tmp/sig.err"; check "SIG$sig: says it stopped" $?
  check "SIG$sig: the log has its header and rows" "$([ "$(wc -l <"$tmp/sig.tsv")" -ge 2 ]; echo $?)"
  rm -f "$tmp/sig.fcl" "$tmp/sig.tsv"
done

echo "trainer-pitt: $pass passed, $fail failed"
[ $fail -eq 0 ]
