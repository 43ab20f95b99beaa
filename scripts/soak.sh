#!/usr/bin/env bash
# Soak test (issue 10, docs/hardening.md): the real-time demo for --minutes (default 10) with its
# resident memory sampled every --every seconds (default 5). Passes when the mean RSS of the last
# minute is within --tolerance (default 5 %) of the first minute's.
#
#   scripts/soak.sh [--minutes M] [--every S] [--tolerance PCT] [--sarpd BIN] [--out DIR] [-- DEMO ARGS]
#
# Writes DIR/rss.csv (seconds, rss_kib), DIR/soak.json and the demo's own outputs in DIR/demo.
set -euo pipefail
cd "$(dirname "$0")/.."

minutes=10
every=5
tolerance=5
sarpd=build/release/sarpd
out=out/soak
demo_args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --minutes) minutes="$2"; shift 2 ;;
    --every) every="$2"; shift 2 ;;
    --tolerance) tolerance="$2"; shift 2 ;;
    --sarpd) sarpd="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --) shift; demo_args=("$@"); break ;;
    -h|--help) sed -n '2,9p' "$0"; exit 0 ;;
    *) echo "soak.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
if [ ! -x "$sarpd" ]; then
  echo "soak.sh: $sarpd not found: build it first (make build)" >&2
  exit 2
fi
if [ "$minutes" -lt 2 ]; then
  echo "soak.sh: --minutes must be at least 2 (the first and the last minute are compared)" >&2
  exit 2
fi

rm -rf "$out"
mkdir -p "$out"
duration=$((minutes * 60))
"$sarpd" demo --realtime --duration "$duration" --out "$out/demo" "${demo_args[@]}" \
  >"$out/demo.log" 2>&1 &
pid=$!
echo "seconds,rss_kib" >"$out/rss.csv"
start=$(date +%s.%N)
while kill -0 "$pid" 2>/dev/null; do
  rss=$(awk '/^VmRSS:/ {print $2}' "/proc/$pid/status" 2>/dev/null || true)
  now=$(date +%s.%N)
  [ -n "$rss" ] && awk -v a="$now" -v b="$start" -v r="$rss" 'BEGIN {printf "%.1f,%s\n", a - b, r}' \
    >>"$out/rss.csv"
  sleep "$every"
done
rc=0
wait "$pid" || rc=$?
if [ "$rc" -ne 0 ]; then
  echo "soak.sh: the demo failed (exit $rc); its output: $out/demo.log" >&2
  tail -5 "$out/demo.log" >&2
  exit 1
fi

python3 - "$out" "$duration" "$tolerance" <<'PY'
import csv, json, sys
out, duration, tolerance = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
rows = [(float(r["seconds"]), int(r["rss_kib"])) for r in csv.DictReader(open(f"{out}/rss.csv"))]
# The demo runs `duration` seconds of real time after its set-up; the first minute counts from
# the first sample, the last minute ends at the last sample taken while it ran.
t0, t1 = rows[0][0], rows[-1][0]
first = [r for t, r in rows if t - t0 <= 60.0]
last = [r for t, r in rows if t1 - t <= 60.0]
mean = lambda v: sum(v) / len(v)
change = 100.0 * (mean(last) - mean(first)) / mean(first)
result = {
    "samples": len(rows), "seconds_sampled": round(t1 - t0, 1),
    "rss_first_minute_mib": round(mean(first) / 1024.0, 1),
    "rss_last_minute_mib": round(mean(last) / 1024.0, 1),
    "rss_peak_mib": round(max(r for _, r in rows) / 1024.0, 1),
    "change_percent": round(change, 2), "tolerance_percent": tolerance,
    "pass": abs(change) <= tolerance,
}
json.dump(result, open(f"{out}/soak.json", "w"), indent=2)
print(f"soak: first minute {result['rss_first_minute_mib']} MiB, last minute "
      f"{result['rss_last_minute_mib']} MiB ({change:+.2f} %), peak {result['rss_peak_mib']} MiB, "
      f"{len(rows)} samples over {t1 - t0:.0f} s: {'pass' if result['pass'] else 'FAIL'}")
sys.exit(0 if result["pass"] else 1)
PY
