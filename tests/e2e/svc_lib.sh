# tests/e2e/svc_lib.sh: the run log's checks (fgctl --log, hal/svc) that the
# e2e scripts of every backend make (sourced; the caller has check NAME RC
# and its cwd at the repository's root).
#
# log_check WHAT FILE ROBOT: the log is in place with no temporary left, it
# decodes (build/tests/test_svc --count), holds one description, a frame
# per step and a command per frame (+ stops), and names ROBOT. Sets
# log_desc, log_frames, log_cmds for later checks (a replay's).
log_check() {
  local what=$1 file=$2 robot=$3 counts
  [ -f "$file" ] && ! ls "$(dirname "$file")/.$(basename "$file").tmp."* >/dev/null 2>&1
  check "$what: the log is in place, no temporary left" $?
  counts=$(build/tests/test_svc --count "$file")
  check "$what: the log decodes ($counts)" $?
  log_desc=$(echo "$counts" | awk '{print $2}')
  log_frames=$(echo "$counts" | awk '{print $4}')
  log_cmds=$(echo "$counts" | awk '{print $6}')
  [ "$log_desc" = 1 ] && [ "${log_frames:-0}" -gt 50 ] && [ "${log_cmds:-0}" -ge "${log_frames:-0}" ]
  check "$what: one description, a frame per step, a command per frame (+ stops)" $?
  echo "$counts" | grep -q "robot $robot\$"
  check "$what: the log names the robot ($robot)" $?
}
