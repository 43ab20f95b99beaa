# `sarpd demo`: short lock-step runs of both scenarios and a short real-time run write every
# output; bad input is one error line, exit 2.
source "$(dirname "$0")/../lib/assert.sh"

OUT="$WORK/demo"
expect_exit 0 "$SARPD" demo --out "$OUT" --world nominal --duration 1.5 --delay 1.0 --seed 3 \
  --handeye-error-mm 0 --handeye-error-deg 0 --no-tracking
expect_stdout_contains "prediction IoU mean"
for f in demo.mp4 metrics.json timing.json report.md prediction_iou.png tip_errors.png fps.png; do
  [ -s "$OUT/$f" ] || fail "demo did not write $f"
done
[ -z "$(find "$OUT" -name '*.partial*')" ] || fail "partial files left: $(ls "$OUT")"
grep -q '"scenario": "peg-transfer"' "$OUT/metrics.json" || fail "metrics.json lacks the scenario"
grep -q '"seed": 3' "$OUT/metrics.json" || fail "metrics.json lacks the seed"
grep -q '"iou_mean"' "$OUT/metrics.json" || fail "metrics.json lacks prediction.iou_mean"
grep -q '"fps_mean": 30.0' "$OUT/metrics.json" || fail "render.fps_mean is not the 30 Hz display rate"
grep -q 'latency' "$OUT/metrics.json" && fail "metrics.json has a wall-clock key"
grep -q '"mode": "lockstep"' "$OUT/timing.json" || fail "timing.json lacks the mode"
# The video is H.264, as ffprobe (FFmpeg's, not OpenCV's reader) sees it, and the report says so.
codec=$(ffprobe -v error -select_streams v:0 -show_entries stream=codec_name -of csv=p=0 \
  "$OUT/demo.mp4") || fail "ffprobe cannot read demo.mp4"
[ "$codec" = "h264" ] || fail "demo.mp4's codec is '$codec', expected h264"
grep -q '"codec": "h264"' "$OUT/metrics.json" || fail "metrics.json does not say the video is h264"
grep -qF -- '- video: [demo.mp4](demo.mp4), codec h264' "$OUT/report.md" ||
  fail "report.md does not name the video's codec: $(head -c 600 "$OUT/report.md")"
grep -q '"wall_s"' "$OUT/timing.json" || fail "timing.json lacks wall_s"

# The recorded da Vinci motion through the same pipeline.
DV="$WORK/davinci"
expect_exit 0 "$SARPD" demo --out "$DV" --scenario davinci-replay --duration 1.2 --delay 0.4 \
  --no-tracking
grep -q '"scenario": "davinci-replay"' "$DV/metrics.json" || fail "davinci-replay metrics.json: $(head -c 300 "$DV/metrics.json")"
grep -q '"PSM1"' "$DV/metrics.json" || fail "davinci-replay metrics.json lacks PSM1"

# Real time: threads on the wall clock; frames come out, timing.json says how it went.
RT="$WORK/realtime"
expect_exit 0 "$SARPD" demo --out "$RT" --realtime --duration 2 --delay 0.5 --no-tracking
for f in demo.mp4 metrics.json timing.json report.md; do
  [ -s "$RT/$f" ] || fail "demo --realtime did not write $f"
done
grep -q '"mode": "realtime"' "$RT/timing.json" || fail "timing.json of --realtime: $(head -c 300 "$RT/timing.json")"
python3 - "$RT/metrics.json" <<'PY' || fail "demo --realtime metrics are not sane: $(head -c 600 "$RT/metrics.json")"
import json, sys
m = json.load(open(sys.argv[1]))
assert m["frames"] > 0, m["frames"]
assert m["render"]["fps_mean"] is None or 0 < m["render"]["fps_mean"] <= 1000
# Over every frame, the warm-up included: on a loaded machine the 2 s run may display only the
# warm-up's frames, which the main figures leave out.
assert 1.0 < m["including_warmup"]["kinematics_only"]["tip_error_mm_mean"] < 30.0
PY

# The HD option: the calibration's lenses on a 960x540 sensor (small, to keep the test short).
expect_exit 0 "$SARPD" demo --out "$WORK/small" --duration 0.7 --image-size 960x540
python3 - "$WORK/small/metrics.json" <<'PY' || fail "metrics.json of the resampled rig"
import json, sys
m = json.load(open(sys.argv[1]))
assert m["frames"] >= 1, m["frames"]
PY
expect_exit 2 "$SARPD" demo --out "$WORK/bad" --image-size 960by540
expect_stderr_contains "--image-size"
expect_one_line_stderr

# The realistic world, the default: metrics.json says what the console was up against.
RW="$WORK/realistic"
expect_exit 0 "$SARPD" demo --out "$RW" --duration 2.5 --seed 1001 --no-tracking
python3 - "$RW/metrics.json" <<'PY' || fail "realistic metrics.json lacks world.*: $(head -c 600 "$RW/metrics.json")"
import json, sys
w = json.load(open(sys.argv[1]))["world"]
assert w["name"] == "realistic" and w["seed"] == 1001, w
assert 5.0 < w["slave_lag_ms"] < 150.0, w
assert w["joint_tracking_error_rms_deg"] > 0 and w["insertion_tracking_error_rms_mm"] > 0, w
assert 0.1 < w["kinematic_tip_error_rms_mm"] < 10.0, w
assert w["lens_reprojection_shift_px"] > 0, w
PY
grep -q '"name": "nominal"' "$OUT/metrics.json" || fail "the --world nominal run's world is not nominal"
python3 - "$OUT/metrics.json" <<'PY' || fail "the nominal world has a drawn look"
import json, sys
assert json.load(open(sys.argv[1]))["world"]["look"] is None
PY
python3 - "$RW/metrics.json" <<'PY' || fail "the realistic world's look is not in metrics.json"
import json, sys
look = json.load(open(sys.argv[1]))["world"]["look"]
assert look["background"] in ("tissue", "bench"), look
assert 3000 <= look["light_temperature_k"] <= 6500, look
assert look["auto_exposure"] is True and 70 <= look["jpeg_quality"] <= 95, look
assert 8.0 <= look["exposure_ms"] <= 20.0, look  # motion blur
PY
grep -q '"instruments": "console"' "$RW/metrics.json" || fail "the realistic world's default instruments are not the console's model"
# dVRK's meshes in the world's images (sim/dvrk_instrument.hpp); a bad value is one line, exit 2.
expect_exit 0 "$SARPD" demo --out "$WORK/dvrk" --instruments dvrk --duration 1 --seed 1001 --no-tracking
grep -q '"instruments": "dvrk"' "$WORK/dvrk/metrics.json" || fail "--instruments dvrk is not in metrics.json"
expect_exit 2 "$SARPD" demo --out "$WORK/bad" --instruments wood
expect_stderr_contains "--instruments: unknown instruments 'wood'"
expect_one_line_stderr
expect_exit 2 "$SARPD" demo --out "$WORK/bad" --background lawn
expect_stderr_contains "--background: unknown background 'lawn'"
expect_one_line_stderr

# Error paths.
expect_exit 2 "$SARPD" demo --out "$WORK/bad" --world mars
expect_stderr_contains "--world: unknown world 'mars'"
expect_one_line_stderr
expect_exit 2 "$SARPD" demo --out "$WORK/bad" --image-mode gray
expect_stderr_contains "--image-mode: unknown image mode 'gray'"
expect_one_line_stderr
expect_exit 2 "$SARPD" demo --out "$WORK/bad" --predictor oracle
expect_stderr_contains "--predictor"
expect_stderr_contains "oracle"
expect_one_line_stderr
expect_exit 2 "$SARPD" demo --out "$WORK/bad" --world realistic --focal-error-pct 50
expect_stderr_contains "--focal-error-pct"
expect_one_line_stderr
for seed in -3 1.5 x; do
  expect_exit 2 "$SARPD" demo --out "$WORK/bad" --seed "$seed"
  expect_stderr_contains "--seed"
  expect_one_line_stderr
done
expect_exit 2 "$SARPD" demo --out "$WORK/bad" --scenario no-such-task
expect_stderr_contains "unknown scenario 'no-such-task'"
expect_stderr_contains "davinci-replay"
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
