# Small assertions for the CLI tests (sourced). Each failure prints what was expected and exits 1.
set -euo pipefail
SARPD="$1"
DATA="$2"
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT

fail() { echo "FAIL: $*" >&2; exit 1; }

# expect_exit CODE CMD...: runs CMD, stores stdout/stderr in $WORK/out, $WORK/err
expect_exit() {
  local want="$1"; shift
  set +e
  "$@" >"$WORK/out" 2>"$WORK/err"
  local got=$?
  set -e
  [ "$got" -eq "$want" ] || fail "'$*' exited $got, expected $want; stderr: $(cat "$WORK/err")"
}

expect_stderr_contains() {
  grep -qF -- "$1" "$WORK/err" || fail "stderr lacks '$1': $(cat "$WORK/err")"
}

expect_stdout_contains() {
  grep -qF -- "$1" "$WORK/out" || fail "stdout lacks '$1': $(head -c 2000 "$WORK/out")"
}

# expect_stdout_matches ERE: some line of stdout matches the extended regular expression
expect_stdout_matches() {
  grep -qE -- "$1" "$WORK/out" || fail "no line of stdout matches '$1': $(head -c 2000 "$WORK/out")"
}

# stderr must be exactly one line (the CLI's contract for errors)
expect_one_line_stderr() {
  local n
  n=$(wc -l <"$WORK/err")
  [ "$n" -eq 1 ] || fail "stderr has $n lines, expected 1: $(cat "$WORK/err")"
}

# For commands that report progress on stderr before they can know the input is bad: exactly one
# error line, and it is the last.
expect_one_error_line() {
  local n
  n=$(grep -c "error" "$WORK/err" || true)
  [ "$n" -eq 1 ] || fail "stderr has $n error lines, expected 1: $(cat "$WORK/err")"
  tail -n 1 "$WORK/err" | grep -q "^sarpd: error: " || fail "the error is not last: $(cat "$WORK/err")"
}
