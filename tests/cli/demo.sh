# `sarpd demo`: a short lock-step run writes every output; bad input is one error line, exit 2.
source "$(dirname "$0")/../lib/assert.sh"

OUT="$WORK/demo"
expect_exit 0 "$SARPD" demo --out "$OUT" --duration 1.5 --delay 1.0 --seed 3 \
  --handeye-error-mm 0 --handeye-error-deg 0 --no-tracking
expect_stdout_contains "prediction IoU mean"
for f in demo.mp4 metrics.json report.md prediction_iou.png tip_errors.png fps.png; do
  [ -s "$OUT/$f" ] || fail "demo did not write $f"
done
[ -z "$(find "$OUT" -name '*.partial*')" ] || fail "partial files left: $(ls "$OUT")"
grep -q '"scenario": "peg-transfer"' "$OUT/metrics.json" || fail "metrics.json lacks the scenario"
grep -q '"seed": 3' "$OUT/metrics.json" || fail "metrics.json lacks the seed"
grep -q '"iou_mean"' "$OUT/metrics.json" || fail "metrics.json lacks prediction.iou_mean"

# Error paths: nothing implemented is faked.
expect_exit 2 "$SARPD" demo --out "$WORK/bad" --scenario davinci-replay
expect_stderr_contains "davinci-replay"
expect_stderr_contains "not implemented"
expect_one_line_stderr
expect_exit 2 "$SARPD" demo --out "$WORK/bad" --scenario no-such-task
expect_stderr_contains "only peg-transfer exists"
expect_one_line_stderr
expect_exit 2 "$SARPD" demo --out "$WORK/bad" --realtime
expect_stderr_contains "--realtime"
expect_one_line_stderr
expect_exit 2 "$SARPD" demo --out "$WORK/bad" --delay -1
expect_stderr_contains "--delay"
expect_one_line_stderr
expect_exit 2 "$SARPD" demo --out "$WORK/bad" --handeye-error-mm -3
expect_stderr_contains "handeye_error_mm"
expect_one_line_stderr
[ ! -e "$WORK/bad" ] || fail "a failed demo created its output folder"
touch "$WORK/file"
expect_exit 2 "$SARPD" demo --out "$WORK/file/sub" --duration 1
expect_stderr_contains "--out"
echo "demo: ok"
