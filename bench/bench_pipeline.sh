#!/usr/bin/env bash
# bench/bench_pipeline.sh: issue 4's figures from `make bench`: the wall time to
# learn BG, BL and BR (the pipeline of docs/trainer.md, "Learning for real",
# with --check val), and how often the whole learned controller reaches the
# goal on the five single-robot test worlds, per learning seed and in mean,
# next to the expert, for the paper's classifier system and for the TD
# learner (--learner td). Prints figures; asserts nothing about them.
# BENCH_PIPELINE_SEEDS (2) learning seeds, BENCH_PIPELINE_EVAL (20) seeds a world,
# BENCH_PIPELINE_LEARNERS ("paper td"). With 3 or more seeds it also scores the
# vote of the seeds' controllers (trainer vote, docs/trainer.md "Voting over runs").
set -u
cd "$(dirname "$0")/.."
T=${TRAINER:-./trainer}
n=${BENCH_PIPELINE_SEEDS:-2}
learners=${BENCH_PIPELINE_LEARNERS:-paper td}
ev=${BENCH_PIPELINE_EVAL:-20}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
V="--check val --check-episodes 3 --eval-seeds 0 --quiet --jobs 1"
W="--world open --world cluttered --world narrow --world corridor --world u-trap"
secs() { date +%s.%N; }
score() { # FILE or "" (the expert): successes of the five worlds' runs
  local r=(); [ -n "$1" ] && r=(--rules "$1")
  "$T" eval "${r[@]}" --seeds "$ev" $W --json | sed -n 's/.*"overall": {"runs": \([0-9]*\), "successes": \([0-9]*\).*/\2 \1/p'
}
read -r es er <<<"$(score "")"
echo "expert rules: $es/$er successes on open, cluttered, narrow, corridor, u-trap ($ev seeds)"
for L in $learners; do
  # the paper's BG runs 8000 episodes (docs/trainer.md); td's own defaults
  bg_eps="--episodes 8000"; [ "$L" = td ] && bg_eps=""
  echo "--learner $L"
  printf '%-5s %8s %8s %8s   %s\n' seed BG_s BL_s BR_s "learned: successes"
  tot=0; runs=0
  for s in $(seq 1 "$n"); do
    t0=$(secs)
    "$T" --learner "$L" --base BG --world train-bg2 $bg_eps $V --seed "$s" -o "$tmp/bg.fcl" >/dev/null || exit 1
    t1=$(secs)
    "$T" --learner "$L" --base BL --init "$tmp/bg.fcl" --scratch $V --seed "$s" -o "$tmp/bl.fcl" >/dev/null || exit 1
    t2=$(secs)
    "$T" --learner "$L" --base BR --init "$tmp/bl.fcl" --scratch $V --seed "$s" -o "$tmp/all.fcl" >/dev/null || exit 1
    t3=$(secs)
    cp "$tmp/all.fcl" "$tmp/$L-s$s.fcl"
    read -r ls lr <<<"$(score "$tmp/all.fcl")"
    printf '%-5s %8.1f %8.1f %8.1f   %d/%d\n' "$s" "$(awk "BEGIN{print $t1 - $t0}")" \
           "$(awk "BEGIN{print $t2 - $t1}")" "$(awk "BEGIN{print $t3 - $t2}")" "$ls" "$lr"
    tot=$((tot + ls)); runs=$((runs + lr))
  done
  echo "learned ($L), mean over $n learning seeds: $tot/$runs ($(( 100 * tot / runs ))%); issue 4's target: 90%"
  if [ "$n" -ge 3 ]; then # the vote of the n controllers (trainer vote; of 2 it is the first)
    "$T" vote --quiet -o "$tmp/vote.fcl" "$tmp/$L"-s*.fcl || exit 1
    read -r vs vr <<<"$(score "$tmp/vote.fcl")"
    echo "the vote of the $n learned controllers (trainer vote, every block): $vs/$vr"
  fi
done
