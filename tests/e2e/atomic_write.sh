#!/usr/bin/env bash
# tests/e2e/atomic_write.sh: the programs' outputs through the atomic writer
# (host/io/aw.h). ./sim png -o /dev/full exits 3 with ENOSPC and leaves the
# device node alone (it used to rename a PNG over it, as root, and exit 0);
# so do --write-world, trainer eval --png and fgctl --log (a run with the
# p2os emulator).
# Outputs through a symbolic link land in its target, the link left a link;
# a FIFO and - are written in place. The full device is tried on a node of
# our own first (c 1 7, as root), and /dev/full only when that one survived.
# Prints "N passed, M failed"; exit 0 when nothing failed.
set -u
cd "$(dirname "$0")/../.."
pass=0; fail=0
check() { if [ "$2" = 0 ]; then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL: $1"; fi; }
tmp=$(mktemp -d)
simpid=""
cleanup() { [ -n "$simpid" ] && kill "$simpid" 2>/dev/null; rm -rf "$tmp"; }
trap cleanup EXIT
FCLC=${FCLC:-build/tools/fclc}
is_full() { [ -c "$1" ] && [ "$(stat -c %t,%T "$1")" = 1,7 ]; }

# ---- a full device: exit 3, ENOSPC, the node still a character device ----
full_checks() { # device, label
  ./sim png --world open -o "$1" >/dev/null 2>"$tmp/err"; rc=$?
  check "$2: sim png exits 3 (got $rc)" "$([ $rc = 3 ]; echo $?)"
  grep -q "$1: write failed: No space left on device" "$tmp/err"; r=$?
  check "$2: sim png says ENOSPC ($(cat "$tmp/err"))" $r
  is_full "$1"; check "$2: still the character device 1,7 after sim png" $?
  ./sim --write-world open -o "$1" 2>"$tmp/err"; rc=$?
  check "$2: sim --write-world exits 3 (got $rc)" "$([ $rc = 3 ]; echo $?)"
  is_full "$1"; check "$2: still the device after --write-world" $?
}
own_ok=1
if mknod "$tmp/full" c 1 7 2>/dev/null; then
  before=$fail
  full_checks "$tmp/full" "a node of our own"
  [ "$fail" = "$before" ] || own_ok=0
fi
if [ "$own_ok" = 1 ]; then
  full_checks /dev/full /dev/full
else
  echo "FAIL: /dev/full not tried: the writer broke a device node of its own"; fail=$((fail+1))
fi

# ---- symbolic links: the target written, the link left ----
./sim --write-world open >"$tmp/open.world"
mkdir "$tmp/real"
ln -s real/w.world "$tmp/link.world"
./sim --write-world open -o "$tmp/link.world"; rc=$?
check "sim --write-world through a link exits 0 (got $rc)" "$([ $rc = 0 ]; echo $?)"
[ -L "$tmp/link.world" ] && [ "$(readlink "$tmp/link.world")" = real/w.world ]
check "the link is still the same link" $?
cmp -s "$tmp/real/w.world" "$tmp/open.world"; check "its target has the world" $?
"$FCLC" rules/expert.fcl -o "$tmp/direct.c" --prefix nav_x; check "fclc writes a file" $?
echo old >"$tmp/real/tables.c"
chmod 640 "$tmp/real/tables.c"
ln -s "$tmp/real/tables.c" "$tmp/tables.c"
"$FCLC" rules/expert.fcl -o "$tmp/tables.c" --prefix nav_x; rc=$?
check "fclc through a link exits 0 (got $rc)" "$([ $rc = 0 ]; echo $?)"
[ -L "$tmp/tables.c" ] && cmp -s "$tmp/real/tables.c" "$tmp/direct.c"
check "fclc: the link stays, its target has the tables" $?
[ "$(stat -c %a "$tmp/real/tables.c")" = 640 ]; check "fclc: the target keeps its mode" $?
ls -A "$tmp/real" | grep -q tmp; check "no temporary file left beside the target" "$([ $? = 1 ]; echo $?)"

# ---- a FIFO and standard output, in place ----
mkfifo "$tmp/fifo"
cat "$tmp/fifo" >"$tmp/from-fifo" &
catpid=$!
./sim --write-world open -o "$tmp/fifo"; rc=$?
wait $catpid
check "sim --write-world into a FIFO exits 0 (got $rc)" "$([ $rc = 0 ]; echo $?)"
[ -p "$tmp/fifo" ] && cmp -s "$tmp/from-fifo" "$tmp/open.world"
check "the FIFO is still a FIFO and the reader got the world" $?
./sim --write-world open -o - >"$tmp/dash.world"
cmp -s "$tmp/dash.world" "$tmp/open.world"; check "-o - writes standard output" $?
"$FCLC" rules/expert.fcl -o - --prefix nav_x >"$tmp/dash.c"
cmp -s "$tmp/dash.c" "$tmp/direct.c"; check "fclc -o - writes the same tables to standard output" $?

# ---- trainer eval --png: WORLD.png a link to a full device, exit 3 ----
if [ -c "$tmp/full" ] && is_full "$tmp/full"; then
  mkdir "$tmp/png" && ln -s ../full "$tmp/png/open.png"
  ./trainer eval --world open --png "$tmp/png" >/dev/null 2>"$tmp/err"; rc=$?
  check "trainer eval --png on a full device: exit 3 (got $rc)" "$([ $rc = 3 ]; echo $?)"
  grep -q "open.png: write failed: No space left on device" "$tmp/err"
  check "trainer eval says the picture failed" $?
  [ -L "$tmp/png/open.png" ] && is_full "$tmp/full"; check "the link and the device are left" $?
fi

# ---- fgctl --log on a full device: the run ends (time limit), exit 3 ----
if [ -c "$tmp/full" ] && is_full "$tmp/full"; then
  ./sim --world open --p2os r1 --time-limit 60 >"$tmp/sim.out" 2>"$tmp/sim.err" &
  simpid=$!
  dev=""
  for _ in $(seq 200); do
    dev=$(awk '/^p2os: robot r1 on /{print $NF; exit}' "$tmp/sim.out")
    [ -n "$dev" ] && break
    sleep 0.05
  done
  timeout 60 ./fgctl --hal p2os "$dev" --goal 5,0 --time-limit 2 --quiet --log "$tmp/full" \
    2>"$tmp/fgctl.err"; rc=$?
  check "fgctl --log on a full device: exit 3 (got $rc)" "$([ $rc = 3 ]; echo $?)"
  grep -q "full: write failed: No space left on device (no log written)" "$tmp/fgctl.err"; r=$?
  check "fgctl says the log failed ($(grep -m1 'log\|write' "$tmp/fgctl.err"))" $r
  is_full "$tmp/full"; check "the node is still the device after fgctl" $?
  kill -TERM "$simpid"; wait "$simpid"; simpid=""
fi

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
