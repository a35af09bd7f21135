#!/usr/bin/env bash
# tests/e2e/revise_rules.sh: tools/revise-rules on a tiny train sample (one
# world a family, BL with BR): it writes a rule file the trainer reads, with
# every kept change to BL mirrored in BR, logs each step, and refuses bad
# command lines (exit 2) and bad rule files (exit 1).
set -u
cd "$(dirname "$0")/../.."
pass=0; fail=0
check() { if [ "$2" = 0 ]; then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL: $1"; fi; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

tools/revise-rules --rules rules/expert-hand.fcl -o "$tmp/r.fcl" --bases BL --worlds 1 \
  --log "$tmp/log" 2>"$tmp/err"
check "revise-rules runs (exit 0)" $?
grep -q '^revise-rules: start ' "$tmp/err" && grep -q '^revise-rules: end ' "$tmp/err"
check "progress: the start and end scores" $?
[ "$(grep -c '^BL ' "$tmp/log")" -ge 60 ]; r=$?
check "every BL step is logged ($(grep -c '^BL ' "$tmp/log"))" $r
./trainer eval --rules "$tmp/r.fcl" --world open --seeds 1 >/dev/null 2>&1
check "the output is a rule file the trainer runs" $?
python3 - "$tmp/r.fcl" rules/expert-hand.fcl <<'PY'
import re, sys
def rules(path, block):
    s = open(path).read()
    b = s[s.index("FUNCTION_BLOCK " + block):]
    b = b[:b.index("END_FUNCTION_BLOCK")]
    out = {}
    for m in re.finditer(r"IF Left IS (\w+) AND Front IS (\w+) AND Right IS (\w+) THEN LinVel IS (\w+), RotVel IS (\w+)", b):
        out[m.group(1, 2, 3)] = m.group(4, 5)
    return out
flip = {"HardRight": "HardLeft", "Right": "Left", "Zero": "Zero", "Left": "Right", "HardLeft": "HardRight"}
new_l, new_r = rules(sys.argv[1], "BL"), rules(sys.argv[1], "BR")
old_l, old_r = rules(sys.argv[2], "BL"), rules(sys.argv[2], "BR")
for (l, f, r), (v, w) in new_l.items():
    if (v, w) != old_l[(l, f, r)]:
        assert new_r[(r, f, l)] == (v, flip[w]), ((l, f, r), v, w, new_r[(r, f, l)])
for k, vw in new_r.items():
    l, f, r = k
    if vw != old_r[k]:
        assert new_l[(r, f, l)] != old_l[(r, f, l)], k
PY
check "BL's changes are mirrored in BR, and BR changes only with BL" $?

tools/revise-rules -o "$tmp/x.fcl" --bases BR 2>/dev/null; [ $? = 2 ]
check "--bases BR: exit 2 (BR follows BL)" $?
tools/revise-rules -o "$tmp/x.fcl" --worlds 0 2>/dev/null; [ $? = 2 ]
check "--worlds 0: exit 2" $?
tools/revise-rules --rules "$tmp/none.fcl" -o "$tmp/x.fcl" 2>/dev/null; [ $? = 1 ]
check "a missing rule file: exit 1" $?
printf 'FUNCTION_BLOCK BG\nEND_FUNCTION_BLOCK\n' >"$tmp/bad.fcl"
tools/revise-rules --rules "$tmp/bad.fcl" -o "$tmp/x.fcl" 2>"$tmp/err2"; rc=$?
[ $rc = 1 ] && grep -q "bad.fcl:0: no rules in block" "$tmp/err2"
check "a rule file without the blocks: exit 1, file:line" $?

echo "revise-rules: $pass passed, $fail failed"
[ $fail -eq 0 ]
