# `sarpd study analyze`: the sample trials (tests/data/study) into a fresh directory, and a bad
# trials CSV (exit 2, one line on stderr naming the file and the line).
source "$(dirname "$0")/../lib/assert.sh"

SAMPLE="$(dirname "$0")/../data/study/sample_trials.csv"

expect_exit 0 "$SARPD" study --help
expect_stdout_contains "analyze"

expect_exit 0 "$SARPD" study analyze "$SAMPLE" --out "$WORK/res/study"
expect_stdout_contains "10 participants, 30 recorded trials"
expect_stdout_contains "No SARPD, d = 0 s"
expect_stdout_contains "weighted error 2.5 ± 3.7  time 57.4 ± 14.3 s"
expect_stdout_contains "no-sarpd-d1 vs sarpd-d1: weighted error p = "
expect_stdout_contains "time p = 1.31e-01 (-12.5 %)"
for f in summary.md stats.json weighted_error.png completion_time.png; do
  [ -s "$WORK/res/study/$f" ] || fail "analyze wrote no $f"
done
grep -qF "| SARPD, d = 1 s | 10 | 3.9 ± 2.8 | 50.2 ± 5.0 |" "$WORK/res/study/summary.md" ||
  fail "summary.md lacks Table III's SARPD row: $(cat "$WORK/res/study/summary.md")"
python3 - "$WORK/res/study/stats.json" <<'PY'
import json, sys
stats = json.load(open(sys.argv[1]))
assert [c["condition"] for c in stats["conditions"]] == ["no-sarpd-d0", "no-sarpd-d1", "sarpd-d1"]
assert abs(stats["conditions"][2]["completion_s"]["mean"] - 50.21) < 1e-9
assert len(stats["pairs"]) == 3 and len(stats["trials"]) == 30
PY

# The conditions named: every one of the file's must be there.
expect_exit 0 "$SARPD" study analyze "$SAMPLE" --out "$WORK/two" --conditions no-sarpd-d0,no-sarpd-d1,sarpd-d1
expect_exit 2 "$SARPD" study analyze "$SAMPLE" --out "$WORK/two" --conditions sarpd-d1,no-sarpd-d1
expect_one_line_stderr
expect_stderr_contains "sample_trials.csv:5: unknown condition \"no-sarpd-d0\" (known: sarpd-d1, no-sarpd-d1)"

# A bad time on line 7.
sed '7s/,38\.7,/,"38,7",/' "$SAMPLE" >"$WORK/bad.csv"
expect_exit 2 "$SARPD" study analyze "$WORK/bad.csv" --out "$WORK/bad"
expect_one_line_stderr
expect_stderr_contains "bad.csv:7: completion_s: \"38,7\" is not a number"
[ ! -e "$WORK/bad" ] || fail "analyze wrote outputs for a bad file"

# A participant without a recorded trial in one condition.
grep -v '^P03,sarpd-d1' "$SAMPLE" >"$WORK/unpaired.csv"
expect_exit 2 "$SARPD" study analyze "$WORK/unpaired.csv" --out "$WORK/unpaired"
expect_one_line_stderr
expect_stderr_contains "unpaired.csv:19: unpaired participant P03: no recorded trial in condition sarpd-d1"

expect_exit 2 "$SARPD" study analyze "$WORK/missing.csv" --out "$WORK/m"
expect_one_line_stderr
expect_stderr_contains "missing.csv: cannot open file"
expect_exit 2 "$SARPD" study analyze "$SAMPLE" --out "$WORK/x" --conditions a,a
expect_one_line_stderr
expect_stderr_contains "--conditions: AnalysisOptions.conditions: \"a\" appears twice"
echo "study: ok"
