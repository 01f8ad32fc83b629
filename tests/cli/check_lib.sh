# Sourced by the command-line tests, after they set $tmp (a scratch folder).
# check DESCRIPTION COMMAND...: runs COMMAND with its output in $tmp/last.out and $tmp/last.err (shown
# when it fails), prints "ok: DESCRIPTION" or "FAILED: DESCRIPTION", and counts failures in $fails.
# fail DESCRIPTION: counts a failure found by the test itself (prints "FAILED: DESCRIPTION").
# finish MESSAGE: exits 1 when a check failed, else prints MESSAGE.
fails=0
fail() {
  echo "FAILED: $*"
  fails=$((fails + 1))
}
check() {
  local what="$1"
  shift
  if "$@" > "$tmp/last.out" 2> "$tmp/last.err"; then
    echo "ok: $what"
  else
    echo "FAILED: $what"
    cat "$tmp/last.out" "$tmp/last.err"
    fails=$((fails + 1))
  fi
}
finish() {
  [ "$fails" -eq 0 ] || { echo "$fails check(s) failed"; exit 1; }
  echo "$1"
}
