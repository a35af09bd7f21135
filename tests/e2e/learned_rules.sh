#!/usr/bin/env bash
# tests/e2e/learned_rules.sh: the controller learned from scratch that the
# repository carries (rules/learned.fcl, made by tools/learn-controller:
# `make learned`, the paper's classifier system on the benchmark suite's
# train split, chosen on its validation split; docs/trainer.md, "The
# learned controller"): on the suite's validation sample, as
# learn-controller prints it (the first 5 worlds of each family, 3 seeds:
# 291 runs), at least 85% of runs reach the goal (it was chosen there: a
# regression check, not a result; docs/results.md scores the test split),
# and a controller whose three bases are random messages does far worse.
# TRAINER=path overrides ./trainer.
set -u
cd "$(dirname "$0")/../.."
T=${TRAINER:-./trainer}
pass=0; fail=0
check() { if [ "$2" = 0 ]; then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL: $1"; fi; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
succ() { # eval's arguments: successes of the 291 runs of the validation sample
  "$T" eval "$@" --suite nav --split validation --worlds 5 --seeds 3 --jobs 2 --json 2>/dev/null |
    sed -n 's/.*"overall": {"runs": 291, "successes": \([0-9]*\).*/\1/p'
}

l=$(succ --rules rules/learned.fcl)
[ -n "$l" ] && [ "$l" -ge 248 ]
check "rules/learned.fcl: at least 248 of 291 runs reach the goal (got ${l:-nothing})" $?

# The same file's three bases as random messages: what learning started from.
Q="--episodes 0 --check-every 0 --eval-seeds 0 --quiet"
"$T" --base BG --init rules/learned.fcl --scratch $Q -o "$tmp/r1.fcl" >/dev/null &&
  "$T" --base BL --init "$tmp/r1.fcl" --scratch $Q -o "$tmp/r2.fcl" >/dev/null &&
  "$T" --base BR --init "$tmp/r2.fcl" --scratch $Q -o "$tmp/random.fcl" >/dev/null
check "a controller of random messages is written" $?
r=$(succ --rules "$tmp/random.fcl")
[ -n "$r" ] && [ -n "$l" ] && [ $((r + 100)) -le "$l" ]
check "random messages score at least 100 fewer (got ${r:-nothing} against ${l:-nothing})" $?
echo "learned-rules: rules/learned.fcl ${l:-?} of 291, random messages ${r:-?}"

# Every base was learned: far from the expert's, rule for rule (the expert's
# wall followers ignore Heading: each of their rules stands for three).
rules() { # BLOCK FILE: the block's rules as "antecedent -> consequent", 81 lines
  awk -v b=$1 '$1=="FUNCTION_BLOCK"{on=($2==b)} on && /^ *RULE /{
      sub(/^ *RULE [0-9]+ : IF /,""); sub(/;.*$/,"")
      if ($0 ~ /Heading IS/) print; else for (h in H) print "Heading IS " h " AND " $0
    } BEGIN{H["Right"]; H["Ahead"]; H["Left"]}' "$2" | sort
}
for b in BG BL BR; do
  n=$(rules $b rules/learned.fcl | wc -l)
  same=$(comm -12 <(rules $b rules/learned.fcl) <(rules $b rules/expert.fcl) | wc -l)
  [ "$n" -eq 81 ] && [ "$(rules $b rules/expert.fcl | wc -l)" -eq 81 ] && [ "$same" -le 40 ]
  check "$b: 81 rules, at most half of them the expert's ($same)" $?
done

# The tool that made it (about 5 minutes, so only its command line here;
# bench/bench_learned.sh runs it).
tools/learn-controller --help | grep -q '^Exit codes'; check "learn-controller --help" $?
tools/learn-controller --jobs 0 >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] && grep -q "expected 1 or more" "$tmp/err"; check "learn-controller --jobs 0: exit 2" $?
tools/learn-controller --seed 1x >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] && grep -q "expected an unsigned integer" "$tmp/err"; check "learn-controller --seed 1x: exit 2" $?
tools/learn-controller --bogus >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] && grep -q "'--bogus': unknown" "$tmp/err"; check "learn-controller --bogus: exit 2" $?

echo "learned-rules: $pass passed, $fail failed"
[ $fail -eq 0 ]
