#!/usr/bin/env bash
# Soak test (issue 10, docs/hardening.md): the real-time demo for --minutes (default 10) with its
# resident memory sampled every --every seconds (default 5). Passes when the RSS at the end of
# the run is within --tolerance (default 5 %) of the RSS after minute 1. Each is the mean of the
# samples in the 20 s up to that moment: minute 1 is past the start-up (the GL contexts, the
# scene, the first frames through the delay), which the first minute's mean would mix in.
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
mean = lambda v: sum(v) / len(v)
end = rows[-1][0]  # the last sample taken while the demo ran
def mark(t):
    """Mean RSS (KiB) of the samples in the 20 s up to t."""
    v = [r for s, r in rows if t - 20.0 < s <= t]
    if not v:
        sys.exit(f"soak.sh: no sample in the 20 s before {t:.0f} s: sample more often (--every)")
    return mean(v)
minute_marks = [round(mark(m * 60.0) / 1024.0, 1) for m in range(1, int(end // 60) + 1)]
first, last = mark(60.0), mark(end)
change = 100.0 * (last - first) / first
result = {
    "samples": len(rows), "seconds_sampled": round(end, 1),
    "rss_minute_1_mib": round(first / 1024.0, 1),
    "rss_end_mib": round(last / 1024.0, 1),
    "rss_each_minute_mib": minute_marks,
    "rss_peak_mib": round(max(r for _, r in rows) / 1024.0, 1),
    "change_percent": round(change, 2), "tolerance_percent": tolerance,
    "pass": abs(change) <= tolerance,
}
json.dump(result, open(f"{out}/soak.json", "w"), indent=2)
print(f"soak: {result['rss_minute_1_mib']} MiB after minute 1, {result['rss_end_mib']} MiB at "
      f"{end:.0f} s ({change:+.2f} %), peak {result['rss_peak_mib']} MiB; each minute: "
      f"{', '.join(map(str, minute_marks))} MiB: {'pass' if result['pass'] else 'FAIL'}")
sys.exit(0 if result["pass"] else 1)
PY
