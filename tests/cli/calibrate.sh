# `sarpd sim record --scenario handeye-calibration`, `sarpd calibrate handeye` and `sarpd
# calibrate stereo`: issue 7's accuracy on a simulated capture set, the files the rest of sarpd
# reads, and degenerate data as one error line, exit 2. In the nominal world, where issue 7's
# accuracy is defined: the realistic world's kinematic errors bias any hand-eye fit by millimetres
# (docs/calibration.md).
source "$(dirname "$0")/../lib/assert.sh"

SET="$WORK/set"
expect_exit 0 "$SARPD" sim record --scenario handeye-calibration --out "$SET" --world nominal \
  --seed 2 --arm PSM1
expect_stdout_contains "20 hand-eye captures of PSM1 (2 with a glare)"
for f in captures.json joints.csv rig.xml ground_truth.json images/000_left.png images/019_right.png; do
  [ -f "$SET/$f" ] || fail "the capture set lacks $f"
done

expect_exit 0 "$SARPD" calibrate handeye "$SET" --out "$WORK/cal/PSM1.yaml"
expect_stdout_contains "18 of 20 images used"
expect_stdout_contains "cv::Horaud"
python3 - "$WORK/cal" <<'PY' || fail "the hand-eye report is not right"
import json, sys
d = sys.argv[1]
r = json.load(open(d + "/PSM1-report.json"))
m = {x["method"]: x for x in r["methods"]}
s = m["sarpd"]
# Issue 7: 0.5 mm, 0.1 deg, square within 0.5 %, RMS 0.5 px, at most half OpenCV's best.
assert s["translation_error_mm"] <= 0.5, s
assert s["rotation_error_deg"] <= 0.1, s
assert abs(r["square_error"]) <= 0.005, r["square_error"]
assert r["rms_px"] <= 0.5, r["rms_px"]
best = min(x["translation_error_mm"] for k, x in m.items() if k not in ("sarpd", "sarpd_left", "average") and x["ok"])
assert s["translation_error_mm"] <= 0.5 * best, (s["translation_error_mm"], best)
assert r["used"] == 18 and len(r["per_image"]) == 20, (r["used"], len(r["per_image"]))
# Both cameras by default; the paper's left-image result beside it.
assert r["both_images"] and sum(p["right_used"] for p in r["per_image"]) >= 15, r["per_image"]
assert m["sarpd_left"]["translation_error_mm"] <= 0.5, m["sarpd_left"]
assert r["per_image"][19]["reason"] == "board not found", r["per_image"][19]
for name in ("PSM1-registration-open-cv.json", "PSM1-registration-dVRK.json"):
    t = json.load(open(d + "/" + name))["base-frame"]["transform"]
    assert len(t) == 4 and t[3] == [0, 0, 0, 1], t
PY
grep -q "^arm: PSM1" "$WORK/cal/PSM1.yaml" || fail "PSM1.yaml names no arm"

# The rest of sarpd reads it: the console then knows PSM1's hand-eye to a fraction of a mm.
expect_exit 0 "$SARPD" demo --out "$WORK/demo" --world nominal --duration 1.5 --seed 2 --no-tracking \
  --handeye "$WORK/cal/PSM1.yaml"
python3 - "$WORK/demo/metrics.json" <<'PY' || fail "the demo did not use the calibrated hand-eye"
import json, sys
m = json.load(open(sys.argv[1]))
pt = m["kinematics_only"]["per_tool"]
assert pt["PSM1"]["tip_error_mm_mean"] < 0.5, pt
assert pt["PSM2"]["tip_error_mm_mean"] > 3.0, pt  # still the 8 mm / 4 deg calibration
PY
# dVRK's registration JSON of the same calibration, given as ARM=FILE: the same hand-eye.
expect_exit 0 "$SARPD" demo --out "$WORK/demo-json" --world nominal --duration 1.5 --seed 2 \
  --no-tracking --handeye "PSM1=$WORK/cal/PSM1-registration-open-cv.json"
python3 - "$WORK/demo/metrics.json" "$WORK/demo-json/metrics.json" <<'PY' || fail "the registration JSON is not PSM1.yaml's hand-eye"
import json, sys
a, b = (json.load(open(f))["kinematics_only"]["per_tool"]["PSM1"] for f in sys.argv[1:])
assert abs(a["tip_error_mm_mean"] - b["tip_error_mm_mean"]) < 1e-3, (a, b)
PY
expect_exit 2 "$SARPD" demo --out "$WORK/demo-json2" --duration 1 \
  --handeye "$WORK/cal/PSM1-registration-open-cv.json"
expect_one_line_stderr
expect_stderr_contains "give it as ARM="
printf '{"base-frame": {"reference-frame": "camera", "transform": [[1, 0, 0, 0]]}}\n' >"$WORK/bad-registration.json"
expect_exit 2 "$SARPD" demo --out "$WORK/demo-json3" --duration 1 --handeye "PSM1=$WORK/bad-registration.json"
expect_one_line_stderr
expect_stderr_contains "bad-registration.json: base-frame.transform"
printf 'arm: PSM9\nT_cam_base: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]\n' >"$WORK/psm9.yaml"
expect_exit 2 "$SARPD" demo --out "$WORK/demo9" --duration 1 --handeye "$WORK/psm9.yaml"
expect_one_line_stderr
expect_stderr_contains "arm 'PSM9'"

# Stereo calibration from the same views: both camera_info files and the OpenCV file.
expect_exit 0 "$SARPD" calibrate stereo "$SET" --out "$WORK/stereo"
expect_stdout_contains "views used"
for f in left.yaml right.yaml rig.xml; do [ -f "$WORK/stereo/$f" ] || fail "stereo wrote no $f"; done
grep -q "distortion_model: plumb_bob" "$WORK/stereo/left.yaml" || fail "left.yaml is not a camera_info"

# Degenerate data: one error line naming the cause, exit 2.
degenerate() {  # NAME PYTHON-EDIT: a copy of the set edited, then calibrated
  local dir="$WORK/$1"
  cp -r "$SET" "$dir"
  python3 - "$dir" <<<"$2"
  expect_exit 2 "$SARPD" calibrate handeye "$dir" --out "$WORK/$1.yaml"
  expect_one_error_line
}
degenerate short 'import sys; p = sys.argv[1] + "/joints.csv"; l = open(p).read().splitlines(); open(p, "w").write("\n".join(l[:-2]) + "\n")'
expect_stderr_contains "18 rows of joints for the 20 images"
degenerate few 'import json, sys; p = sys.argv[1] + "/captures.json"; j = json.load(open(p)); j["images"] = j["images"][:2]; json.dump(j, open(p, "w"))
q = sys.argv[1] + "/joints.csv"; l = open(q).read().splitlines(); open(q, "w").write("\n".join(l[:3]) + "\n")'
expect_stderr_contains "only 2 usable images of 2"
# Four captures (three are enough to calibrate), all of the first pose.
degenerate onepose 'import json, sys, shutil; d = sys.argv[1]; j = json.load(open(d + "/captures.json"))
j["images"] = j["images"][:4]; json.dump(j, open(d + "/captures.json", "w"))
for im in j["images"][1:]: shutil.copy(d + "/images/000_left.png", d + "/" + im["left"])
l = open(d + "/joints.csv").read().splitlines(); open(d + "/joints.csv", "w").write("\n".join([l[0]] + [l[1]] * 4) + "\n")'
expect_stderr_contains "the 4 usable captures hold the tool in one pose"
# The wrong board, on the two-image copy: each image is searched in vain, which takes long.
expect_exit 2 "$SARPD" calibrate handeye "$WORK/few" --out "$WORK/x.yaml" --board 7x4
expect_one_error_line
expect_stderr_contains "was not found in any of the 2 images"
expect_exit 2 "$SARPD" calibrate handeye "$WORK/none" --out "$WORK/x.yaml"
expect_one_line_stderr
echo "calibrate: ok"
