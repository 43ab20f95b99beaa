# `sarpd sim record` and `sarpd replay`: the round trip gives the demo's metrics.json byte for
# byte in the nominal world (the realistic world's encoders and sensor draw their noise per frame
# taken, so its replay matches the demo to micrometres: sim_pipeline_test checks that); damaged
# datasets are one error line naming the file, exit 2.
source "$(dirname "$0")/../lib/assert.sh"

DS="$WORK/ds"
expect_exit 0 "$SARPD" sim record --out "$DS" --world nominal --duration 1.6 --seed 4
expect_stdout_contains "49 frames"
for f in index.json rig.xml robot.json commands.json ground_truth.json frames/rest_left.png \
         frames/000048_right.png truth/000048_tools.png; do
  [ -s "$DS/$f" ] || fail "sim record did not write $f"
done
[ ! -e "$DS.partial" ] || fail "sim record left $DS.partial"
python3 - "$DS/index.json" <<'PY' || fail "index.json: $(head -c 400 "$DS/index.json")"
import json, sys
i = json.load(open(sys.argv[1]))
assert i["format"] == "sarpd-dataset" and i["version"] == 1, i
assert i["scenario"] == "peg-transfer" and i["seed"] == 4 and i["frame_count"] == 49, i
PY

expect_exit 0 "$SARPD" replay "$DS" --out "$WORK/replay" --delay 1 --no-tracking
for f in demo.mp4 metrics.json timing.json report.md; do
  [ -s "$WORK/replay/$f" ] || fail "replay did not write $f"
done
expect_exit 0 "$SARPD" demo --out "$WORK/demo" --world nominal --duration 1.6 --seed 4 --delay 1 \
  --no-tracking
cmp "$WORK/replay/metrics.json" "$WORK/demo/metrics.json" ||
  fail "replay and demo metrics differ: $(diff "$WORK/replay/metrics.json" "$WORK/demo/metrics.json" | head -20)"

# The console's live speed on a recording (sarpd bench console): both replays run and report.
BDS="$WORK/bench-ds"
expect_exit 0 "$SARPD" sim record --out "$BDS" --duration 2.6 --seed 4 --image-size 360x288
expect_exit 0 "$SARPD" bench console "$BDS" --json
python3 - "$WORK/out" <<'PY' || fail "bench console: $(cat "$WORK/out")"
import json, sys
b = json.loads(open(sys.argv[1]).read().strip().splitlines()[-1])
assert b["size"] == "360x288" and b["display"] == "present", b
assert b["frames"] > 30 and 0 <= b["frames_skipped"] <= b["frames"], b
# On the wall clock: displayed at all, and the latencies measured (no speed is asserted here).
assert 0 < b["display_fps"] <= 31 and 0 < b["passthrough_fps"] <= 31, b
assert 0 < b["arrival_to_display_ms_p50"] <= b["arrival_to_display_ms_p95"], b
assert b["tracking"] and b["track_hz"] > 0, b
PY
expect_exit 2 "$SARPD" bench console "$BDS" --duration 1.5
expect_stderr_contains "the warm-up of 1 s and one second timed need more"
expect_one_line_stderr
expect_exit 2 "$SARPD" bench console "$BDS" --tracking-rate -1
expect_stderr_contains "--tracking-rate"
expect_one_line_stderr

# Refused: an --out in use, an unknown scenario.
expect_exit 2 "$SARPD" sim record --out "$DS" --duration 1
expect_stderr_contains "not an empty folder"
expect_one_line_stderr
expect_exit 2 "$SARPD" sim record --out "$WORK/x" --scenario nope
expect_stderr_contains "unknown scenario"
expect_one_line_stderr
[ ! -e "$WORK/x" ] || fail "a failed record created its folder"

# Damaged datasets.
damaged() { rm -rf "$WORK/dmg"; cp -r "$DS" "$WORK/dmg"; }
damaged; rm "$WORK/dmg/index.json"
expect_exit 2 "$SARPD" replay "$WORK/dmg" --out "$WORK/bad"
expect_stderr_contains "$WORK/dmg/index.json"
expect_one_line_stderr
damaged; rm "$WORK/dmg/frames/000007_left.png"
expect_exit 2 "$SARPD" replay "$WORK/dmg" --out "$WORK/bad"
expect_stderr_contains "000007_left.png: missing"
expect_one_line_stderr
damaged; sed -i 's/"robot.json"/"..\/ds\/robot.json"/' "$WORK/dmg/index.json"
expect_exit 2 "$SARPD" replay "$WORK/dmg" --out "$WORK/bad"
expect_stderr_contains "names a file outside the folder"
expect_one_line_stderr
damaged; sed -i 's/"version": 1/"version": 2/' "$WORK/dmg/index.json"
expect_exit 2 "$SARPD" replay "$WORK/dmg" --out "$WORK/bad"
expect_stderr_contains "version 2 is not supported"
expect_one_line_stderr
damaged; sed -i 's/"command_count": 161/"command_count": 160/' "$WORK/dmg/index.json"
expect_exit 2 "$SARPD" replay "$WORK/dmg" --out "$WORK/bad"
expect_stderr_contains "command_count"
expect_one_line_stderr
[ ! -e "$WORK/bad" ] || fail "a failed replay created its output folder"
# An unreadable frame is found when it is due: an error, and no metrics.json or report.md.
damaged; echo "not a png" > "$WORK/dmg/frames/000002_left.png"
expect_exit 2 "$SARPD" replay "$WORK/dmg" --out "$WORK/bad2"
expect_stderr_contains "000002_left.png"
# (after the progress lines of the frames before it)
tail -n 1 "$WORK/err" | grep -q "^sarpd: error: .*000002_left.png" || fail "last line: $(tail -n 1 "$WORK/err")"
[ ! -e "$WORK/bad2/metrics.json" ] && [ ! -e "$WORK/bad2/report.md" ] &&
  [ ! -e "$WORK/bad2/demo.mp4" ] || fail "a failed replay left outputs: $(ls "$WORK/bad2")"
expect_exit 2 "$SARPD" sim record --out "$WORK/bad-seed" --seed -3
expect_stderr_contains "--seed"
expect_one_line_stderr
echo "dataset: ok"
