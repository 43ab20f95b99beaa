#!/usr/bin/env bash
# The evaluation protocol's report (docs/metrics.md, "Evaluation protocol"): `sarpd demo` on the
# held-out seeds, once per predictor, and one table of every run's figures with their means.
# Tuning uses seeds 1-50 only; the report uses 1001 and above, which no tuning has seen.
#
#   scripts/evaluate.sh [--seeds FIRST-LAST] [--duration S] [--predictors "setpoint dynamic"]
#                       [--sarpd BIN] [--out DIR] [-- DEMO ARGS]
#
# Defaults: seeds 1001-1010, 30 s, the realistic world, d = 1 s, calibration 8 mm / 4 deg (the
# demo's defaults), both predictors. Writes DIR/<predictor>-<seed>/ (each run's outputs),
# DIR/runs.json and DIR/table.md, and prints the table.
set -euo pipefail
cd "$(dirname "$0")/.."

seeds=1001-1010
duration=30
predictors="setpoint dynamic"
sarpd=build/release/sarpd
out=out/evaluate
demo_args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --seeds) seeds="$2"; shift 2 ;;
    --duration) duration="$2"; shift 2 ;;
    --predictors) predictors="$2"; shift 2 ;;
    --sarpd) sarpd="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --) shift; demo_args=("$@"); break ;;
    -h|--help) sed -n '2,11p' "$0"; exit 0 ;;
    *) echo "evaluate.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
if ! [[ "$seeds" =~ ^([0-9]+)-([0-9]+)$ ]] || [ "${BASH_REMATCH[1]}" -gt "${BASH_REMATCH[2]}" ]; then
  echo "evaluate.sh: --seeds: FIRST-LAST with FIRST <= LAST, got '$seeds'" >&2
  exit 2
fi
first=${BASH_REMATCH[1]}
last=${BASH_REMATCH[2]}
if [ "$first" -le 50 ]; then
  echo "evaluate.sh: note: seeds 1-50 are the tuning seeds; a report uses 1001 and above" >&2
fi
[ -x "$sarpd" ] || { echo "evaluate.sh: --sarpd: $sarpd is not an executable (build it first)" >&2; exit 2; }
mkdir -p "$out"

runs=()
for predictor in $predictors; do
  for seed in $(seq "$first" "$last"); do
    dir="$out/$predictor-$seed"
    echo "evaluate.sh: seed $seed, --predictor $predictor" >&2
    "$sarpd" demo --world realistic --seed "$seed" --duration "$duration" \
      --predictor "$predictor" --out "$dir" "${demo_args[@]}" > "$dir.log" 2>&1 ||
      { echo "evaluate.sh: the run failed (see $dir.log):" >&2; tail -3 "$dir.log" >&2; exit 1; }
    runs+=("$predictor:$seed:$dir/metrics.json")
  done
done

python3 - "$out" "$duration" "${runs[@]}" <<'PY'
import json, sys

out, duration, runs = sys.argv[1], sys.argv[2], sys.argv[3:]
columns = [  # (heading, group, key, format)
    ("IoU", "prediction", "iou_mean", "{:.3f}"),
    ("pred. tip mm", "prediction", "tip_error_mm_mean", "{:.2f}"),
    ("pred. joint tip mm", "prediction", "joint_tip_error_mm_mean", "{:.2f}"),
    ("track tip mm", "tracking", "tip_error_mm_mean", "{:.2f}"),
    ("kin. only mm", "kinematics_only", "tip_error_mm_mean", "{:.2f}"),
    ("tracking share", "tracking", "tracking_share", "{:.2f}"),
    ("wrong locks", "tracking", "wrong_lock_share", "{:.3f}"),
    ("slave lag ms", "world", "slave_lag_ms", "{:.0f}"),
    ("kin. error mm", "world", "kinematic_tip_error_rms_mm", "{:.2f}"),
    ("lens shift px", "world", "lens_reprojection_shift_px", "{:.2f}"),
]
rows = []
for run in runs:
    predictor, seed, path = run.split(":", 2)
    m = json.load(open(path))
    values = [m.get(group, {}).get(key) for _, group, key, _ in columns]
    rows.append({"predictor": predictor, "seed": int(seed), "values": values,
                 "warmup_s": m.get("warmup_s")})
json.dump(rows, open(f"{out}/runs.json", "w"), indent=1)

def cell(v, fmt):
    return "n/a" if v is None else fmt.format(v)

lines = [f"Realistic world, d = 1 s, {duration} s, calibration 8 mm / 4 deg, "
         f"warm-up {rows[0]['warmup_s'] if rows else '?'} s.", ""]
lines.append("| predictor | seed | " + " | ".join(c[0] for c in columns) + " |")
lines.append("|---|---|" + "---|" * len(columns))
for predictor in dict.fromkeys(r["predictor"] for r in rows):
    mine = [r for r in rows if r["predictor"] == predictor]
    for r in mine:
        lines.append(f"| {predictor} | {r['seed']} | " +
                     " | ".join(cell(v, c[3]) for v, c in zip(r["values"], columns)) + " |")
    means, worst = [], []
    for i, c in enumerate(columns):
        v = [r["values"][i] for r in mine if r["values"][i] is not None]
        means.append(sum(v) / len(v) if v else None)
    lines.append(f"| **{predictor}** | **mean** | " +
                 " | ".join(cell(v, c[3]) for v, c in zip(means, columns)) + " |")
text = "\n".join(lines) + "\n"
open(f"{out}/table.md", "w").write(text)
print(text, end="")
PY
