#!/usr/bin/env bash
# Runs the libFuzzer targets of the fuzz preset (docs/hardening.md): each over its seed corpus
# (fuzz/corpus/<name>) plus new inputs for --seconds. New inputs that reach new code go to
# build/fuzz/corpus-found/<name> (never into the repository); a crash, a leak, a hang (an input
# running past --timeout) or a bug the target reports is written to build/fuzz/artifacts/ and
# fails the run. CI: 20 s each; acceptance: --seconds 600.
#
#   scripts/fuzz.sh [--seconds N] [--timeout S] [--jobs J] [--build DIR] [TARGET...]
#
# Prints one line per target and writes the table to <build>/fuzz-summary.md.
set -euo pipefail
cd "$(dirname "$0")/.."

seconds=20
timeout=10
jobs=1
build=build/fuzz
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) seconds="$2"; shift 2 ;;
    --timeout) timeout="$2"; shift 2 ;;
    --jobs) jobs="$2"; shift 2 ;;
    --build) build="$2"; shift 2 ;;
    -h|--help) sed -n '2,11p' "$0"; exit 0 ;;
    -*) echo "fuzz.sh: unknown option $1" >&2; exit 2 ;;
    *) targets+=("$1"); shift ;;
  esac
done

if [ ! -f "$build/fuzz/targets.txt" ]; then
  echo "fuzz.sh: $build/fuzz/targets.txt not found: build the fuzz preset first" \
       "(cmake --preset fuzz && cmake --build --preset fuzz)" >&2
  exit 2
fi
if [ ${#targets[@]} -eq 0 ]; then
  mapfile -t targets < <(grep -v '^$' "$build/fuzz/targets.txt")
fi

rm -rf "$build/logs"
mkdir -p "$build/artifacts" "$build/logs"
# LeakSanitizer on: a parser that leaks on bad input fails. The suppression files hold only
# what docs/hardening.md gives a reason for.
# A 16 MB quarantine, not ASan's 256 MB: every OpenCV file is parsed once in a forked child
# (openFileStorageForReading), fork's cost grows with the process's memory, and the default
# quarantine's 400 MB made opencv_calibration 2.4 times slower (docs/hardening.md).
export ASAN_OPTIONS="detect_leaks=1:quarantine_size_mb=16:suppressions=$PWD/tests/sanitizers/asan.supp"
export LSAN_OPTIONS="suppressions=$PWD/tests/sanitizers/lsan.supp"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$PWD/tests/sanitizers/ubsan.supp"

run_one() {
  local name="$1"
  local bin="$build/fuzz/fuzz_$name"
  local found="$build/corpus-found/$name"
  local log="$build/logs/$name.log"
  mkdir -p "$found"
  if [ ! -x "$bin" ]; then
    echo "| $name | - | - | - | - | MISSING ($bin) |"
    return 1
  fi
  local rc=0
  "$bin" -max_total_time="$seconds" -timeout="$timeout" -rss_limit_mb=2048 -max_len=65536 \
         -print_final_stats=1 -artifact_prefix="$build/artifacts/$name-" \
         "$found" "fuzz/corpus/$name" >"$log" 2>&1 || rc=$?
  local execs rate units
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)
  rate=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)
  units=$(find "$found" "fuzz/corpus/$name" -type f | wc -l)
  if [ "$rc" -eq 0 ]; then
    echo "| $name | $seconds | ${execs:-0} | ${rate:-0} | $units | ok |"
  else
    echo "| $name | $seconds | ${execs:-0} | ${rate:-0} | $units | FAILED (exit $rc, $log) |"
    return 1
  fi
}

summary="$build/fuzz-summary.md"
{
  echo "| target | seconds | inputs run | inputs/s | corpus | result |"
  echo "| --- | ---: | ---: | ---: | ---: | --- |"
} >"$summary"
failed=0
if [ "$jobs" -le 1 ]; then
  for name in "${targets[@]}"; do
    line=$(run_one "$name") || failed=1
    echo "$line" | tee -a "$summary"
  done
else
  export -f run_one
  export build seconds timeout
  printf '%s\n' "${targets[@]}" |
    xargs -P "$jobs" -I{} bash -c 'run_one "$@" > "$build/logs/$1.line"' _ {} || failed=1
  for name in "${targets[@]}"; do tee -a "$summary" <"$build/logs/$name.line"; done
fi
if [ "$failed" -ne 0 ]; then
  echo "fuzz.sh: a target failed; its log is named above, its input in $build/artifacts/" >&2
  for log in "$build"/logs/*.log; do
    if grep -q "ERROR: libFuzzer\|==ERROR\|BUG:\|runtime error" "$log"; then
      echo "---- $log" >&2
      grep -m1 -B2 -A30 "ERROR: libFuzzer\|==ERROR\|BUG:\|runtime error" "$log" >&2 || true
    fi
  done
  exit 1
fi
echo "fuzz.sh: ${#targets[@]} targets, $seconds s each: no crash, leak or hang ($summary)"
