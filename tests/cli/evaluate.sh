# scripts/evaluate.sh: one held-out seed, both predictors, a short run: one row per run and a
# mean per predictor, each figure the run's own metrics.json value; bad input is refused.
source "$(dirname "$0")/../lib/assert.sh"

EVAL="$(dirname "$0")/../../scripts/evaluate.sh"
expect_exit 0 "$EVAL" --sarpd "$SARPD" --seeds 1001-1001 --duration 2.5 --out "$WORK/eval" -- \
  --no-tracking
expect_stdout_contains "| setpoint | 1001 |"
expect_stdout_contains "| dynamic | 1001 |"
expect_stdout_contains "| **dynamic** | **mean** |"
python3 - "$WORK/eval" <<'PY' || fail "evaluate.sh's table does not match the runs"
import json, sys
out = sys.argv[1]
rows = json.load(open(f"{out}/runs.json"))
assert [(r["predictor"], r["seed"]) for r in rows] == [("setpoint", 1001), ("dynamic", 1001)], rows
for r in rows:
    m = json.load(open(f"{out}/{r['predictor']}-{r['seed']}/metrics.json"))
    assert m["world"]["name"] == "realistic", m["world"]
    assert m["prediction"]["predictor"] == r["predictor"], m["prediction"]["predictor"]
    assert r["values"][0] == m["prediction"]["iou_mean"], (r["values"][0], m["prediction"])
table = open(f"{out}/table.md").read()
assert table.count("| setpoint |") == 1 and table.count("| dynamic |") == 1, table
PY

expect_exit 2 "$EVAL" --sarpd "$SARPD" --seeds 10-5
expect_stderr_contains "--seeds"
expect_exit 2 "$EVAL" --sarpd "$WORK/no-such-sarpd"
expect_stderr_contains "--sarpd"
expect_exit 2 "$EVAL" --bogus
expect_stderr_contains "unknown option --bogus"
echo "evaluate: ok"
