#!/usr/bin/env bash
# tests/e2e/view_lockstep.sh: the live viewer end to end, inside a private
# network namespace: ./sim serve --lockstep --paused (head-on, two robots),
# two fgctl clients, ./sim view, and headless Chromium loading the page.
# From the page's own state (its #probe, dumped with --dump-dom): both
# robots drawn inside the canvas, moved between two captures (the page's
# resume and pause), and the rule base shown for each the one its
# controller published for that step (read back from an lcm-logger log).
# Then the page's pause holds the run, a log plays with seek, and the
# errors: a busy port, an unknown channel, a file that is not an LCM log.
# VIEW_SCREENSHOT=FILE.png keeps the screenshot (docs/viewer.png is one).
set -u
cd "$(dirname "$0")/../.."
# A private network namespace of its own (tools/in-netns: only lo, with
# a multicast route for udpm).
if [ -z "${FGCTL_IN_NETNS:-}" ]; then
  exec env FGCTL_IN_NETNS=1 tools/in-netns bash "$0" "$@"
fi
URL="udpm://239.255.76.67:7667?ttl=0"
PORT=7668
BASE="http://127.0.0.1:$PORT"
PY=/usr/bin/python3

pass=0; fail=0
check() { # name, condition result
  if [ "$2" = 0 ]; then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL: $1"; fi
}
tmp=$(mktemp -d); trap 'kill $(jobs -p) 2>/dev/null; wait 2>/dev/null; rm -rf "$tmp"' EXIT
command -v chromium >/dev/null || { echo "chromium is missing (tools/deps)"; exit 1; }

# The page as headless Chromium draws it: its probe, after N updates.
capture() { # out.json [extra chromium args...]
  local out=$1; shift
  timeout 60 chromium --headless --no-sandbox --disable-gpu --user-data-dir="$tmp/chr" \
    --window-size=1400,820 --virtual-time-budget=4000 --dump-dom "$@" "$BASE/?frames=4" \
    >"$tmp/dom.html" 2>>"$tmp/chromium.err"
  sed -n 's/.*<pre id="probe"[^>]*>\([^<]*\)<\/pre>.*/\1/p' "$tmp/dom.html" >"$out"
  [ -s "$out" ] || { echo "capture $out: no probe in:"; head -c 400 "$tmp/dom.html"; grep -v dbus "$tmp/chromium.err" | tail -5; return 1; }
}
snapshot() { curl -s --max-time 5 "$BASE/snapshot.json"; }
control() { curl -s --max-time 5 -X POST "$BASE/control?op=$1${2:+&t=$2}"; }

lcm-logger --lcm-url="$URL" "$tmp/run.lcmlog" >/dev/null 2>&1 &
logger=$!
./sim view --lcm "$URL" --port $PORT --quiet 2>"$tmp/view.err" &
# The viewer first, so that it hears the paused run's first frames.
for i in $(seq 1 100); do curl -s --max-time 1 "$BASE/snapshot.json" >/dev/null && break; sleep 0.05; done
./sim serve --world head-on --lockstep --paused --max-time 120 --session e2e-view \
  --lcm "$URL" >"$tmp/srv.out" 2>"$tmp/srv.err" &
for r in a b; do
  ./fgctl --hal sim --robot $r --lcm "$URL" --quiet 2>"$tmp/$r.err" &
done

# Both robots described, and a controller state from each (frame 0 answered).
ok=1
for i in $(seq 1 100); do
  if snapshot | $PY -c 'import json,sys; d=json.load(sys.stdin); sys.exit(0 if len(d["robots"]) == 2 and all(r["state"] for r in d["robots"]) else 1)' 2>/dev/null; then
    ok=0; break
  fi
  sleep 0.1
done
check "the viewer hears the run: two robots with their controller's state" $ok
[ $ok = 0 ] || snapshot | head -c 600

capture "$tmp/p1.json"
check "chromium draws the page (first capture)" $?
control step >/dev/null
control resume | grep -q '"ok"'
check "the page's resume is taken" $?
sleep 0.4
control pause | grep -q '"ok"'
check "the page's pause is taken" $?
sleep 0.3
s1=$(snapshot | $PY -c 'import json,sys; d=json.load(sys.stdin); print(d["step"], d["paused"])')
sleep 0.6
s2=$(snapshot | $PY -c 'import json,sys; d=json.load(sys.stdin); print(d["step"], d["paused"])')
[ "$s1" = "$s2" ] && [ "${s1#* }" = 1 ] && [ "${s1% *}" -gt 1 ]
check "paused: the run holds at step ${s1% *} ($s1 then $s2)" $?
capture "$tmp/p2.json"
check "chromium draws the page (second capture)" $?
timeout 60 chromium --headless --no-sandbox --disable-gpu --user-data-dir="$tmp/chr" \
  --window-size=1400,820 --virtual-time-budget=4000 --screenshot="$tmp/shot.png" \
  "$BASE/?frames=4&paths=1" >/dev/null 2>>"$tmp/chromium.err"

# The controller's own word: the base of each robot's state for the step
# drawn, from the log (the logger stopped first, so that it is all on disk).
kill -INT $logger; wait $logger 2>/dev/null
$PY - "$tmp/p1.json" "$tmp/p2.json" "$tmp/run.lcmlog" >"$tmp/verdict" 2>&1 <<'PYEOF'
import json, struct, sys
p1, p2 = (json.load(open(f)) for f in sys.argv[1:3])
data = open(sys.argv[3], "rb").read()
def lcm_str(b, at):
    n = struct.unpack(">i", b[at:at + 4])[0]
    return b[at + 4:at + 3 + n].decode(), at + 4 + n
base_of = {}  # (robot, seq) -> base_name, from FGCTL_STATE_<robot>
at = 0
while at + 28 <= len(data):
    sync, _, _, cl, dl = struct.unpack(">IqqII", data[at:at + 28])
    ch = data[at + 28:at + 28 + cl].decode()
    msg = data[at + 28 + cl:at + 28 + cl + dl]
    at += 28 + cl + dl
    if not ch.startswith("FGCTL_STATE_"):
        continue
    _, o = lcm_str(msg, 8)                       # session
    seq = struct.unpack(">q", msg[o:o + 8])[0]; o += 8
    robot, o = lcm_str(msg, o)
    o += 8 + 1                                   # t, base
    base, o = lcm_str(msg, o)
    base_of[(robot, seq)] = base
bad = []
for name, p in (("first", p1), ("second", p2)):
    drawn = {d["name"]: d for d in p["drawn"]}
    shown = {s["name"]: s["base"] for s in p["shown"]}
    if sorted(drawn) != ["a", "b"] or not all(d["inside"] for d in drawn.values()):
        bad.append(f"{name} capture: drawn {p['drawn']}, expected a and b inside the canvas")
    for r, d in drawn.items():
        want = base_of.get((r, d["seq"]))
        if want is None or shown.get(r) != want or d["base"] != want:
            bad.append(f"{name} capture: {r} at step {d['seq']} shows {shown.get(r)}, its controller said {want}")
moved = [r for r in ("a", "b") if r in {d["name"] for d in p1["drawn"]} and r in {d["name"] for d in p2["drawn"]}
         and abs(next(d for d in p1["drawn"] if d["name"] == r)["x"] - next(d for d in p2["drawn"] if d["name"] == r)["x"]) > 0.05]
if moved != ["a", "b"]:
    bad.append(f"robots that moved between the captures: {moved}, expected a and b")
print("\n".join(bad) if bad else f"ok: steps {p1['step']} -> {p2['step']}, a {p1['drawn']} -> {p2['drawn']}")
sys.exit(1 if bad else 0)
PYEOF
r=$?
check "both robots drawn, moved, and shown with their controller's base: $(head -c 300 "$tmp/verdict")" $r
sz=$(stat -c %s "$tmp/shot.png" 2>/dev/null || echo 0)
[ "$sz" -gt 20000 ]
check "a screenshot ($sz bytes)" $?
[ -n "${VIEW_SCREENSHOT:-}" ] && cp "$tmp/shot.png" "$VIEW_SCREENSHOT"

curl -s --max-time 5 "$BASE/path?robot=a" | grep -q '"length"'
check "the shortest path on request" $?
curl -s --max-time 5 "$BASE/" | grep -q '<canvas id="world"'
check "the page is served by the program" $?
! grep -q 'https\?://' host/view/page/index.html host/view/page/view.js host/view/page/view.css
check "the page loads nothing from outside" $?

# Errors: a busy port, an unknown channel, a file that is not an LCM log.
./sim view --lcm "$URL" --port $PORT --quiet 2>"$tmp/busy.err"
rc=$?
[ $rc -eq 3 ] && grep -q "127.0.0.1:$PORT: .*busy" "$tmp/busy.err"
r=$?
check "a busy port: exit 3 and why (rc $rc: $(head -c 200 "$tmp/busy.err"))" $r
./sim view --channel FGCTL_NOPE --port 7669 2>"$tmp/chan.err"
rc=$?
[ $rc -eq 2 ] && grep -q "unknown channel" "$tmp/chan.err"
check "an unknown channel: exit 2 (rc $rc)" $?
./sim view --port x 2>"$tmp/port.err"
rc=$?
[ $rc -eq 2 ] && grep -q "^sim view: --port 'x' is not a number; expected a port, 1..65535$" "$tmp/port.err"
check "a port that is not a number: exit 2, the number parser's message (rc $rc)" $?
./sim view --bogus 2>"$tmp/opt.err"
rc=$?
[ $rc -eq 2 ] && grep -q "^sim view: unknown option '--bogus'$" "$tmp/opt.err"
check "an unknown option: exit 2, named by sim view (rc $rc)" $?
head -c 3000 /dev/urandom >"$tmp/junk.lcmlog"
./sim view --log "$tmp/junk.lcmlog" --port 7669 2>"$tmp/junk.err"
rc=$?
[ $rc -eq 1 ] && grep -q "junk.lcmlog: byte 0: not an LCM log" "$tmp/junk.err"
check "not an LCM log: exit 1 with the byte (rc $rc)" $?

# The run's log played back, with a seek to its start.
./sim view --log "$tmp/run.lcmlog" --port 7669 --quiet 2>"$tmp/play.err" &
for i in $(seq 1 50); do curl -s --max-time 1 "http://127.0.0.1:7669/snapshot.json" | grep -q '"source":"log"' && break; sleep 0.1; done
curl -s --max-time 5 -X POST "http://127.0.0.1:7669/control?op=seek&t=0" | grep -q '"ok"'
check "log: seek to the start" $?
sleep 0.2
curl -s --max-time 5 "http://127.0.0.1:7669/snapshot.json" | $PY -c '
import json,sys; d=json.load(sys.stdin); l=d["log"]
sys.exit(0 if l["length"] > 0.5 and len(d["robots"]) == 2 and d["step"] <= 1 else 1)'
check "log: played from its start, both robots, a length" $?

# A real robot's view: fgctl on the P2OS emulator, --publish without a ttl.
./sim view --lcm "$URL" --port 7670 --session p2os --quiet 2>"$tmp/robot-view.err" &
for i in $(seq 1 100); do curl -s --max-time 1 "http://127.0.0.1:7670/snapshot.json" >/dev/null && break; sleep 0.05; done
./sim --world open --p2os r1 >"$tmp/emu.out" 2>&1 &
for i in $(seq 1 100); do grep -q '/dev/pts/' "$tmp/emu.out" && break; sleep 0.05; done
pty=$(grep -o '/dev/pts/[0-9]*' "$tmp/emu.out" | head -1)
timeout 20 ./fgctl --hal p2os "$pty" --goal 1.5,0 --publish "udpm://239.255.76.67:7667" --quiet \
  2>"$tmp/p2os.err"
r=$?
check "fgctl --hal p2os --publish reaches its goal ($(tail -c 200 "$tmp/p2os.err"))" $r
curl -s --max-time 5 "http://127.0.0.1:7670/snapshot.json" | $PY -c '
import json,sys; d=json.load(sys.stdin); r=d["robots"]
sys.exit(0 if len(r) == 1 and r[0]["name"] == "r1" and r[0]["pose_from"] == "estimate"
         and r[0]["pose"][0] > 1.0 and r[0]["state"] and r[0]["state"]["base"] in ("BG", "BL", "BR") else 1)'
check "a real robot shown: its frames (its own pose) and its controller's state" $?

[ $fail -eq 0 ] || { cat "$tmp/verdict" "$tmp/srv.err" "$tmp/view.err" "$tmp"/a.err "$tmp"/b.err; tail -5 "$tmp/chromium.err"; }
echo "view_lockstep: $pass passed, $fail failed"
[ $fail -eq 0 ]
