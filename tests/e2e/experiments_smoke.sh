#!/usr/bin/env bash
# tests/e2e/experiments_smoke.sh: tools/experiments --smoke (one seed, short
# runs, a short learning run) into a temp dir; checks that every table and
# figure docs/results.md promises is there and well formed. Never writes docs/.
set -u
cd "$(dirname "$0")/../.."
pass=0; fail=0
check() { if [ "$2" = 0 ]; then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL: $1"; fi; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
# tools/experiments and tools/figures.py need matplotlib: Debian's python3
# (the script's first line), not a python3 earlier on PATH.
py=${PYTHON:-/usr/bin/python3}

# tools/figures.py on its own: a line plot, a bar chart and a contact sheet
# are PNGs; a bad cell is NAME:LINE, a sheet of a file that is not a PNG is
# FILE:0; the same data give the same bytes.
printf 'x\ta\ta:lo\ta:hi\n0\t0.5\t0.4\t0.6\n1\tnan\t-\t-\n2\t0.7\t0.6\t0.8\n' >"$tmp/d.tsv"
"$py" - "$tmp" <<'PY'
import os, sys
sys.path.insert(0, "tools")
import figures as F
tmp = sys.argv[1]
errors = []
PNG = b"\x89PNG\r\n\x1a\n"
d = open(os.path.join(tmp, "d.tsv")).read()
for kind, draw in (("line", F.line), ("bar", F.bar)):
    png = draw(d, "d.tsv", "t", "x", "y", 0, 1)
    if png[:8] != PNG or len(png) < 1000:
        errors.append("%s: not a PNG" % kind)
    if draw(d, "d.tsv", "t", "x", "y", 0, 1) != png:
        errors.append("%s: the same data, other bytes" % kind)
    open(os.path.join(tmp, kind + ".png"), "wb").write(png)
if F.line(d.replace("0.7", "0.9"), "d.tsv", "t", "x", "y") == F.line(d, "d.tsv", "t", "x", "y"):
    errors.append("line: other data, the same picture")
for bad, where in [("x\ta\n0\tzz\n", "bad.tsv:2: cell of column a"),
                   ("x\ta\n0\t1\t2\n", "bad.tsv:2: 3 cells; expected 2"),
                   ("x\n0\n", "bad.tsv:1: a header"),
                   ("x\ta\tb:lo\n0\t1\t2\n", "bad.tsv:1: column b:lo has no series b"),
                   ("x\ta\n", "bad.tsv:1: no data rows")]:
    try:
        F.bar(bad, "bad.tsv", "t", "x", "y")
        errors.append("bad data drawn: %r" % bad)
    except ValueError as ex:
        if where not in str(ex):
            errors.append("bad data %r: %s" % (bad, ex))
try:
    F.line("x\ta\nfoo\t1\n", "bad.tsv", "t", "x", "y")
    errors.append("line: a label as x drawn")
except ValueError as ex:
    if "bad.tsv:2:" not in str(ex):
        errors.append("line x: %s" % ex)
s = F.sheet([os.path.join(tmp, "line.png")] * 3, "title", ["a", "b"], cols=2, scale=0.5)
if s[:8] != PNG:
    errors.append("sheet: not a PNG")
try:
    F.sheet([os.path.join(tmp, "line.png"), os.path.join(tmp, "d.tsv")])
    errors.append("sheet: a .tsv accepted as a PNG")
except ValueError as ex:
    if "d.tsv:0: cannot read as PNG" not in str(ex):
        errors.append("sheet: %s" % ex)
for e in errors:
    print(e)
sys.exit(1 if errors else 0)
PY
check "tools/figures.py: line, bar and sheet are PNGs; bad data is NAME:LINE" $?

# tools/experiments runs by its own first line; with a python3 that has no
# matplotlib it says so and exits 1 (no traceback).
[ "$(head -1 tools/experiments)" = "#!/usr/bin/python3" ]; check "tools/experiments runs on Debian's python3" $?
mkdir -p "$tmp/nompl/matplotlib" && echo 'raise ImportError("no matplotlib here")' >"$tmp/nompl/matplotlib/__init__.py"
PYTHONPATH="$tmp/nompl" "$py" tools/experiments --help >/dev/null 2>"$tmp/err"; rc=$?
[ $rc = 1 ] && grep -q "python3-matplotlib" "$tmp/err" && ! grep -q Traceback "$tmp/err"
check "without matplotlib: exit 1 and the package to install" $?
tools/experiments --out /dev/full/x >/dev/null 2>"$tmp/err"; rc=$?
[ $rc = 3 ] && grep -q "^experiments: /dev/full/x[a-z/]*: Not a directory" "$tmp/err"
check "an output directory that cannot be made: exit 3, PATH: why" $?

# The driver's log reader and curves on hand-made logs of the two formats
# (trainer learn --log, trainer pitt --log), and their figure.
"$py" - "$tmp" <<'PY'
import importlib.machinery, importlib.util, os, shutil, sys
tmp = sys.argv[1]
ld = importlib.machinery.SourceFileLoader("experiments", "tools/experiments")
spec = importlib.util.spec_from_loader("experiments", ld)
X = importlib.util.module_from_spec(spec)
ld.exec_module(X)
errors = []
def write(name, text):
    p = os.path.join(tmp, name)
    open(p, "w").write(text)
    return p
H = "episode\tsteps\treward\tsuccess\tcollision\tmean_strength\n"
a = write("a.tsv", H + "".join("%d\t%d\t%g\t%d\t%d\t9.5\n" % (e, 100 + e, e / 10.0, e > 6, e <= 6)
                               for e in range(1, 11)))
b = write("b.tsv", H + "".join("%d\t%d\t%g\t%d\t%d\t9.5\n" % (e, 50, 1.0, e > 8, 0)
                               for e in range(1, 11)))
ra, rb = X.read_log(a, X.LEARN_LOG_HEADER), X.read_log(b, X.LEARN_LOG_HEADER)
if len(ra) != 10 or ra[0] != {"episode": 1, "steps": 101, "reward": 0.1, "success": 0,
                              "collision": 1, "mean_strength": 9.5}:
    errors.append("read_log: %r" % ra[:1])
if sum(r["steps"] for r in ra) != 1055:
    errors.append("steps column sum")
w, bins = X.binned([ra, rb], "episode", ["success", "reward"], bins=5)
# windows of 2 episodes; the last (9, 10): a 1.0, b 1.0 -> mean 1; first: 0, 0
if w != 2 or len(bins) != 5 or bins[-1][0] != 10 or bins[-1][1]["success"] != (1.0, 1.0, 1.0):
    errors.append("binned: %r" % bins)
m, lo, hi = bins[0][1]["reward"]
if abs(m - 0.575) > 1e-9 or abs(lo - 0.15) > 1e-9 or hi != 1.0:
    errors.append("binned reward: %r" % (bins[0][1]["reward"],))
for bad, where in [("episode\tsteps\n1\t2\n", ":1: header"),
                   (H + "1\t2\t3\t1\t0\n", ":2: 5 cells"),
                   (H + "1\t2\t3\t1\t0\t9.5\n2\tx\t3\t1\t0\t9\n", ":3: a cell")]:
    try:
        X.read_log(write("bad.tsv", bad), X.LEARN_LOG_HEADER)
        errors.append("bad log accepted: %r" % bad)
    except ValueError as ex:
        if where not in str(ex) or "bad.tsv" not in str(ex):
            errors.append("bad log message: %s" % ex)
P = "generation\tsteps\tbest_fitness\tmean_fitness\tbest_successes\n"
pl = X.read_log(write("p.tsv", P + "1\t500\t0.5\t0.1\t2\n2\t500\t0.7\t0.3\t4\n"),
                X.PITT_LOG_HEADER)
if [r["best_successes"] for r in pl] != [2, 4]:
    errors.append("pitt log")
rows = [[x] + list(c["success"]) for x, c in bins]
class A:
    out, trainer, sim, jobs = tmp, "./trainer", "./sim", 1
R = X.Runner(A)
os.makedirs(R.fig, exist_ok=True)
fig = R.figure("line", "curve", ["x", "BG", "BG:lo", "BG:hi"], rows, "t", "episode", "success",
               0, 1)
R.pool.shutdown()
shutil.rmtree(R.work)
want = "x\tBG\tBG:lo\tBG:hi\n" + "".join("\t".join(X.fmt_cell(v) for v in r) + "\n" for r in rows)
if fig != "results/curve.png" or open(os.path.join(tmp, "results", "curve.png"), "rb").read(8) \
        != b"\x89PNG\r\n\x1a\n" or open(os.path.join(tmp, "results", "curve.tsv")).read() != want:
    errors.append("the figure of a learning curve and its .tsv")
# The driver's writer, as host/io/aw.h: through a link to its target, the
# link left; a device in place (a node of our own: c 1 7 is /dev/full's),
# its error raised (main: exit 3), the node left a device.
import errno, stat
os.makedirs(os.path.join(tmp, "real"))
os.symlink("real/t.tsv", os.path.join(tmp, "link.tsv"))
X.write_atomic(os.path.join(tmp, "link.tsv"), "x\n")
if not os.path.islink(os.path.join(tmp, "link.tsv")) or \
        open(os.path.join(tmp, "real", "t.tsv")).read() != "x\n":
    errors.append("write_atomic through a link")
full = os.path.join(tmp, "full")
try:
    os.mknod(full, 0o600 | stat.S_IFCHR, os.makedev(1, 7))
except OSError:
    full = None  # not root: the device case is atomic_write.sh's
if full:
    try:
        X.write_atomic(full, b"\x89PNG" * 4096)
        errors.append("write_atomic on a full device: no error")
    except OSError as ex:
        if ex.errno != errno.ENOSPC:
            errors.append("write_atomic on a full device: %s" % ex)
    if not stat.S_ISCHR(os.stat(full).st_mode):
        errors.append("write_atomic replaced a device node")
for e in errors:
    print(e)
sys.exit(1 if errors else 0)
PY
check "the learning-log reader, the curves, their figure and the driver's writer (hand-made logs)" $?

tools/experiments --smoke --suite-worlds 2 --trainer "${TRAINER:-./trainer}" --out "$tmp/out" >"$tmp/log" 2>&1; rc=$?
check "tools/experiments --smoke exits 0" $rc
[ $rc = 0 ] || cat "$tmp/log"
! grep -qs "(smoke run)" docs/results.md && [ -s "$tmp/out/results.md" ] && [ -d "$tmp/out/results/paths" ]
check "the smoke run writes into its own directory, not docs/" $?

md="$tmp/out/results.md"
[ -s "$md" ]; check "results.md written" $?
"$py" - "$tmp/out" <<'PY'
import os, re, sys
out = sys.argv[1]
md = open(os.path.join(out, "results.md")).read()
errors = []
# Every figure the page links is there, a PNG, non-empty.
figs = re.findall(r"!\[[^\]]*\]\(([^)]+\.png)\)", md)
if len(figs) < 25:
    errors.append("only %d figures linked" % len(figs))
for f in figs:
    p = os.path.join(out, f)
    if not os.path.isfile(p) or os.path.getsize(p) < 100:
        errors.append("missing or empty figure " + f)
    elif open(p, "rb").read(8) != b"\x89PNG\r\n\x1a\n":
        errors.append("not a PNG: " + f)
# The tables and their rows.
def rows_after(heading):
    i = md.find(heading)
    if i < 0:
        errors.append("no section " + heading)
        return []
    rest = md[i:].split("\n")
    t, started = [], False
    for l in rest[1:]:
        if l.startswith("|"):
            started = True
            t.append(l)
        elif started:
            break
    return [l.split("|")[1].strip() for l in t[2:]]
worlds = ["open", "cluttered", "narrow", "corridor", "u-trap", "crossing", "head-on"]
if rows_after("## 1. The expert rules") != worlds:
    errors.append("section 1 rows: %s" % rows_after("## 1. The expert rules"))
if rows_after("## 2. Selectors") != worlds + ["overall"]:
    errors.append("section 2 rows")
for h, n in [("### 3a.", 6), ("### 3b.", 6), ("### 3c.", 6), ("### 4a.", 6), ("### 4b.", 6),
             ("### 4c.", 7), ("### 5a.", 6), ("### 5b.", 6), ("### 6a.", 7),
             ("### 6c.", 2), ("### 6e.", 6)]:
    r = rows_after(h)
    if len(r) != n:
        errors.append("%s: %d rows, expected %d" % (h, len(r), n))
if "## 6. Learned rules" not in md:
    errors.append("no section 6")
# 6a's second table (path, ratio, time, clearance) and the paths of both.
i = md.find("### 6a.")
if md[i:].find("| world | path m |") < 0:
    errors.append("6a: no path/time/clearance table")
# 6a's held-out table: generated worlds, expert / BG only / learned / the shipped file.
j = md[i:].find("**Held out: 10 generated worlds**")
if j < 0:
    errors.append("6a: no held-out table of generated worlds")
else:
    g = [l for l in md[i + j:].split("\n\n")[1].split("\n") if l.startswith("|")]
    if [l.split("|")[1].strip() for l in g[2:]] != ["expert", "BG only", "learned",
                                                      "rules/learned.fcl"]:
        errors.append("6a held out: rows %r" % g)
    if "--world gen:1-10 --seeds 1" not in md[i:]:
        errors.append("6a held out: no command")
for w in worlds:
    if "(results/paths/learned-vs-expert-%s.png)" % w not in md:
        errors.append("6a: no picture of both paths in " + w)
# 5b: a row per robot of crossing (4) and head-on (2).
if [r for r in rows_after("### 5b.")] != ["crossing"] * 4 + ["head-on"] * 2:
    errors.append("5b: rows")
for f in ("frames-crossing-expert.png", "frames-crossing-learned.png"):
    if "(results/%s)" % f not in md:
        errors.append("5c: no contact sheet " + f)
# 6b: either the curves from the log (BG, BL, BR: success and reward) or the marker.
sec = md[md.find("### 6b."):md.find("### 6c.")]
if "needs trainer learn --log" in sec:
    if "could not be read" in sec:
        errors.append("6b: " + [l for l in sec.split("\n") if "could not be read" in l][0])
    elif "results/learning-curve-bg.png" not in sec:
        errors.append("6b: fallback curve missing")
else:
    for b in ("bg", "bl", "br"):
        for k in ("curve", "reward"):
            if "results/learning-%s-%s.png" % (k, b) not in sec:
                errors.append("6b: no learning-%s-%s.png" % (k, b))
    if len(rows_after("### 6b.")) != 3:
        errors.append("6b: table rows")
sec = md[md.find("### 6d."):md.find("### 6e.")]
if "needs trainer pitt" not in sec and (len(rows_after("### 6d.")) != 8 or
                                         "results/learning-curve-pitt.png" not in sec):
    errors.append("6d: neither the comparison (8 rows, the curve) nor 'needs trainer pitt'")
if "results/noise-transfer.png" not in md:
    errors.append("6e: no figure")
i = md.find("## Against the paper")
if i < 0 or md[i:].count("\n- **") < 8:
    errors.append("no generated comparison with the paper (8 claims or more)")
# 7: the suite's table has a row per family, the bar its computed lines.
fams = ["doors", "posts", "walls", "corridors", "traps", "clutter", "clutter-lm", "head-on",
        "junction", "swap", "overtake"]
if rows_after("### 7a.") != fams + ["overall", "mean of families"]:
    errors.append("7a rows: %s" % rows_after("### 7a."))
sec = md[md.find("## 7. The benchmark suite"):md.find("## Against the paper")]
bar = re.findall(r"^- (Mean of families|Multi-robot families)[^\n]* — \*\*(met|not met)\*\*",
                 sec, re.M)
if [b[0] for b in bar] != ["Mean of families"] * 2 + ["Multi-robot families"]:
    errors.append("7b: bar lines %r" % bar)
for s in ("--split test", "for reporting only", "every run and snapshot chosen on its validation split",
          "<!-- section:suite -->", "<!-- /section:suite -->", "### 7d."):
    if s not in sec and s not in md:
        errors.append("7: no %r" % s)
# 8: the learning curves on validation, both learners, both x axes.
sec = md[md.find("## 8. Learning curves on validation"):md.find("## Against the paper")]
if rows_after("## 8. Learning curves") != ["paper", "td"]:
    errors.append("8 rows: %s" % rows_after("## 8. Learning curves"))
for k in ("successes", "collisions"):
    for x in ("episodes", "seconds"):
        f = "results/curve-%s-%s.png" % (k, x)
        if f not in sec:
            errors.append("8: no %s" % f)
        else:
            head = open(os.path.join(out, f.replace(".png", ".tsv"))).readline()
            if head != "x\tpaper\tpaper:lo\tpaper:hi\ttd\ttd:lo\ttd:hi\n":
                errors.append("8: %s header %r" % (f, head))
for s in ("**validation** worlds 6-15", "--check-log", "<!-- section:curves -->"):
    if s not in sec and s not in md:
        errors.append("8: no %r" % s)
# Every .tsv next to a figure has a header and rows.
for f in os.listdir(os.path.join(out, "results")):
    if f.endswith(".tsv"):
        lines = open(os.path.join(out, "results", f)).read().split("\n")
        if len(lines) < 3:
            errors.append("short data file " + f)
for e in errors:
    print(e)
sys.exit(1 if errors else 0)
PY
check "results.md: every table has its rows, every figure is a PNG" $?

# --sections suite on a copy whose other content was changed: only the part
# between the suite's markers is new, the rest byte for byte the same.
mkdir -p "$tmp/part"
"$py" - "$md" "$tmp/part/results.md" <<'PY'
import sys
t = open(sys.argv[1]).read()
b, e = "<!-- section:suite -->", "<!-- /section:suite -->"
i, j = t.index(b), t.index(e)
t = ("hand-written line\n" + t[:i] + "other content\n\n" + b + "\nstale\n" + t[j:]
     + "trailing text, no newline")
open(sys.argv[2], "w").write(t)
PY
cp "$tmp/part/results.md" "$tmp/before.md"
tools/experiments --sections suite --suite-worlds 2 --trainer "${TRAINER:-./trainer}" --out "$tmp/part" >"$tmp/log2" 2>&1; rc=$?
check "tools/experiments --sections suite exits 0" $rc
[ $rc = 0 ] || cat "$tmp/log2"
"$py" - "$tmp/before.md" "$tmp/part/results.md" <<'PY'
import sys
old, new = open(sys.argv[1]).read(), open(sys.argv[2]).read()
b, e = "<!-- section:suite -->", "<!-- /section:suite -->"
cut = lambda t: (t[:t.index(b)], t[t.index(b):t.index(e)], t[t.index(e):])
(o1, om, o2), (n1, nm, n2) = cut(old), cut(new)
ok = o1 == n1 and o2 == n2 and "stale" not in nm and "## 7. The benchmark suite" in nm
sys.exit(0 if ok else 1)
PY
check "--sections suite: the suite's part new, the rest byte-identical" $?
ls "$tmp/part" | grep -q '\.tmp$'; [ $? = 1 ]; check "--sections suite leaves no temp file" $?

# A page written before the markers: the section goes in before Against the
# paper; a section there without markers is refused.
"$py" - <<'PY'
import importlib.machinery, importlib.util, sys
ld = importlib.machinery.SourceFileLoader("experiments", "tools/experiments")
spec = importlib.util.spec_from_loader("experiments", ld)
X = importlib.util.module_from_spec(spec)
ld.exec_module(X)
old = "# Results\n\n## 6. Learned rules\n\nsix\n\n## Against the paper\n\n- x\n"
t = X.replace_section(old, "suite", "## 7. The benchmark suite\n\nseven\n")
want = old.replace("## Against", "<!-- section:suite -->\n\n## 7. The benchmark suite\n\n"
                   "seven\n\n<!-- /section:suite -->\n\n## Against")
errors = [] if t == want else ["inserted: %r" % t]
try:
    X.replace_section(old, "learn", "## 6. new\n")
    errors.append("an unmarked section 6 was replaced")
except ValueError:
    pass
print("\n".join(errors))
sys.exit(1 if errors else 0)
PY
check "replace_section: inserted before Against the paper; unmarked sections refused" $?

echo "experiments_smoke: $pass passed, $fail failed"
[ "$fail" = 0 ]
