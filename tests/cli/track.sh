# `sarpd track` and `sarpd bench track`: the tracker over a short recorded dataset cuts the
# calibration's tip error by far, the JSON has one entry per frame and tool and agrees with its
# summary; bad input is one error line, exit 2.
source "$(dirname "$0")/../lib/assert.sh"

DS="$WORK/ds"
expect_exit 0 "$SARPD" sim record --out "$DS" --duration 2 --seed 1

# Stereo (the default) over the whole dataset, summarised from 1 s.
expect_exit 0 "$SARPD" track "$DS" --out "$WORK/track.json" --warmup 1
expect_stdout_contains "sarpd track: "
expect_stdout_contains "wrote $WORK/track.json"
[ "$(wc -l <"$WORK/out")" -eq 1 ] || fail "track printed more than one line: $(cat "$WORK/out")"
python3 - "$WORK/track.json" "$DS/index.json" "$DS" <<'PY' || fail "track.json (stereo) is not right"
import json, math, sys
j = json.load(open(sys.argv[1]))
n = json.load(open(sys.argv[2]))["frame_count"]
assert n > 30, n  # 2 s at 30 Hz: more than the 1 s warm-up
assert j["dataset"] == sys.argv[3], j["dataset"]
assert j["eyes"] == "stereo", j["eyes"]
assert j["frames"] == n, (j["frames"], n)
assert j["warmup_s"] == 1.0, j["warmup_s"]
assert j["track_hz"] > 0, j["track_hz"]
pf = j["per_frame"]
assert len(pf) == n, (len(pf), n)
assert [f["index"] for f in pf] == list(range(n)), [f["index"] for f in pf]
stamps = [f["stamp_ns"] for f in pf]
assert all(b > a for a, b in zip(stamps, stamps[1:])), "stamps do not increase"
keys = {"name", "status", "confidence", "tip_error_mm", "kinematics_only_tip_error_mm",
        "reprojection_error_px", "handeye_error_mm", "handeye_error_deg", "templates", "found",
        "kept", "used", "search_radius_px", "problem", "keypoints", "acquired", "window_solved"}
for f in pf:
    assert len(f["tools"]) == 2, f
    assert len({t["name"] for t in f["tools"]}) == 2, [t["name"] for t in f["tools"]]
    for t in f["tools"]:
        assert keys <= set(t), sorted(keys - set(t))
        assert t["status"] in ("initialising", "tracking", "uncertain", "lost"), t["status"]

tr, ko = j["tracking"], j["kinematics_only"]
for k in ("tip_error_mm_mean", "reprojection_error_px_mean", "handeye_error_mm_mean",
          "handeye_error_deg_mean", "confidence_mean", "tracking_share", "per_tool"):
    assert k in tr, k
assert set(tr["per_tool"]) == {t["name"] for t in pf[0]["tools"]}, tr["per_tool"].keys()
# The calibration is 8 mm / 4 deg off: the kinematics alone miss the tip by millimetres, the
# tracker by far less.
assert 2.0 < ko["tip_error_mm_mean"] < 40.0, ko["tip_error_mm_mean"]
assert tr["tip_error_mm_mean"] < 0.3 * ko["tip_error_mm_mean"], (tr["tip_error_mm_mean"],
                                                                 ko["tip_error_mm_mean"])
assert tr["handeye_error_mm_mean"] < 8.0, tr["handeye_error_mm_mean"]
assert tr["tracking_share"] > 0.5, tr["tracking_share"]
assert 0.0 < tr["confidence_mean"] <= 1.0, tr["confidence_mean"]

# The summary is the per-frame values from the warm-up on.
used = [f for f in pf if f["stamp_ns"] >= stamps[0] + 1_000_000_000]
assert 0 < len(used) < n, len(used)
def mean(key):
    v = [t[key] for f in used for t in f["tools"] if t[key] is not None]
    assert v, key
    return sum(v) / len(v)
for group, key, summary_key in ((tr, "tip_error_mm", "tip_error_mm_mean"),
                                (ko, "kinematics_only_tip_error_mm", "tip_error_mm_mean"),
                                (tr, "reprojection_error_px", "reprojection_error_px_mean")):
    assert math.isclose(mean(key), group[summary_key], abs_tol=2e-3), (key, mean(key),
                                                                        group[summary_key])
statuses = [t["status"] for f in used for t in f["tools"]]
share = statuses.count("tracking") / len(statuses)
assert math.isclose(share, tr["tracking_share"], abs_tol=1e-6), (share, tr["tracking_share"])
print(f"stereo: {n} frames, tip error {tr['tip_error_mm_mean']:.2f} mm vs kinematics only "
      f"{ko['tip_error_mm_mean']:.2f} mm, hand-eye {tr['handeye_error_mm_mean']:.2f} mm / "
      f"{tr['handeye_error_deg_mean']:.2f} deg, tracking share {tr['tracking_share']:.2f}, "
      f"{j['track_hz']} Hz")
PY

# Mono, the first 20 frames.
expect_exit 0 "$SARPD" track "$DS" --out "$WORK/mono.json" --eyes mono --max-frames 20
python3 - "$WORK/mono.json" <<'PY' || fail "track.json (mono, 20 frames) is not right"
import json, sys
j = json.load(open(sys.argv[1]))
assert j["eyes"] == "mono", j["eyes"]
assert j["frames"] == 20, j["frames"]
assert len(j["per_frame"]) == 20, len(j["per_frame"])
assert [f["index"] for f in j["per_frame"]] == list(range(20))
# Mono measures in the left image only.
eyes = {k["eye"] for f in j["per_frame"] for t in f["tools"] for k in t["keypoints"]}
assert eyes == {"left"}, eyes
PY
# (and stereo measures in both)
python3 - "$WORK/track.json" <<'PY' || fail "stereo tracking has no right-eye keypoints"
import json, sys
j = json.load(open(sys.argv[1]))
eyes = {k["eye"] for f in j["per_frame"] for t in f["tools"] for k in t["keypoints"]}
assert eyes == {"left", "right"}, eyes
PY

# The calibration 15 mm / 8 deg off, in the realistic world (tuning seed 7: PSM2 is predicted off
# itself, under a light of 3,500 K on a camera that is not white-balanced): the region-based search
# finds the tool the keypoints' windows miss, by its colours against its surroundings (the colour
# model it replaced, fitted to the nominal world's palette, saw no instrument pixel here and left
# the tip 15 mm off); without it (--no-acquisition) the tracker stays near the calibration's error.
FAR="$WORK/far"
expect_exit 0 "$SARPD" sim record --out "$FAR" --duration 2 --seed 7 \
  --handeye-error-mm 15 --handeye-error-deg 8
expect_exit 0 "$SARPD" track "$FAR" --out "$WORK/far.json"
expect_exit 0 "$SARPD" track "$FAR" --out "$WORK/far-none.json" --no-acquisition
python3 - "$WORK/far.json" "$WORK/far-none.json" <<'PY' || fail "the search at 15 mm / 8 deg"
import json, sys
on, off = (json.load(open(p)) for p in sys.argv[1:3])
tools = lambda j: [t for f in j["per_frame"] for t in f["tools"]]
ran = [t for t in tools(on) if t["acquisition_score"] is not None]
assert ran and any(t["acquired"] for t in ran), "the search never ran or never took a hand-eye"
# The region score over the labelling's entropy: at most 1 (the silhouette and its band share no
# colour), 0 where their colours are alike.
assert all(0.0 <= t["acquisition_score"] <= 1.0 for t in ran), ran
assert all(t["acquisition_score"] is None and not t["acquired"] for t in tools(off))
a, b = on["tracking"]["tip_error_mm_mean"], off["tracking"]["tip_error_mm_mean"]
assert b > 10.0, b  # the windows alone do not find them
assert a < 0.2 * b, (a, b)
print(f"15 mm / 8 deg: tip error {a:.2f} mm with the search, {b:.2f} mm without")
PY

# The solve over the last seconds' keypoints (hand_eye_window.hpp) runs once a tool has been
# tracked for 0.6 s (4 frames stored 0.2 s apart), then every 0.5 s; --no-window-solve leaves the EKF
# alone. Seed 5 at 15 mm / 8 deg in the nominal world is where it matters (docs/tracking.md).
WIN="$WORK/win"
expect_exit 0 "$SARPD" sim record --out "$WIN" --world nominal --duration 4 --seed 5 \
  --handeye-error-mm 15 --handeye-error-deg 8
expect_exit 0 "$SARPD" track "$WIN" --out "$WORK/win.json"
expect_exit 0 "$SARPD" track "$WIN" --out "$WORK/win-none.json" --no-window-solve
python3 - "$WORK/win.json" "$WORK/win-none.json" <<'PY' || fail "the window solve"
import json, sys
on, off = (json.load(open(p)) for p in sys.argv[1:3])
tools = lambda j: [t for f in j["per_frame"] for t in f["tools"]]
solved = [f["stamp_ns"] for f in on["per_frame"] for t in f["tools"] if t["window_solved"]]
assert solved, "the window solve never replaced the estimate"
# 4 frames stored 0.2 s apart: the first solve comes 0.6 s after tracking started, at the
# earliest.
assert min(solved) >= on["per_frame"][0]["stamp_ns"] + 600_000_000, min(solved)
assert not any(t["window_solved"] for t in tools(off)), "--no-window-solve solved"
a, b = on["tracking"]["tip_error_mm_mean"], off["tracking"]["tip_error_mm_mean"]
ha, hb = on["tracking"]["handeye_error_mm_mean"], off["tracking"]["handeye_error_mm_mean"]
assert ha < hb and a <= b, (a, b, ha, hb)
print(f"window solve: tip error {a:.2f} mm, hand-eye {ha:.2f} mm with it; {b:.2f} mm, {hb:.2f} mm "
      f"without; {len(solved)} solutions taken")
PY

# A recording without ground truth (a real robot's, docs/datasets.md): the same frames with the
# truth taken out. It is tracked all the same; every figure that needs the truth is null.
REAL="$WORK/real"
cp -r "$DS" "$REAL"
rm -rf "$REAL/ground_truth.json" "$REAL/truth"
python3 - "$REAL/index.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
del j["ground_truth"]
j["scenario"] = "recorded"
json.dump(j, open(sys.argv[1], "w"))
PY
expect_exit 0 "$SARPD" track "$REAL" --out "$WORK/real.json" --max-frames 20
expect_stdout_contains "tip error n/a mm"
python3 - "$WORK/real.json" <<'PY' || fail "track.json without ground truth is not right"
import json, sys
j = json.load(open(sys.argv[1]))
assert j["ground_truth"] is False, j["ground_truth"]
assert j["frames"] == 20 and len(j["per_frame"]) == 20, j["frames"]
tools = [t for f in j["per_frame"] for t in f["tools"]]
assert len(tools) == 40, len(tools)
for t in tools:
    for k in ("tip_error_mm", "kinematics_only_tip_error_mm", "handeye_error_mm",
              "handeye_error_deg"):
        assert t[k] is None, (k, t[k])
    assert t["status"] in ("initialising", "tracking", "uncertain", "lost"), t["status"]
    assert all("true_px" not in k for k in t["keypoints"]), "a keypoint has a true position"
# The tracker ran: it found keypoints and says how sure it is.
assert any(t["found"] > 0 for t in tools), "no keypoint found"
# Locked within 20 frames (a lock that young is mostly labelled uncertain: docs/tracking.md).
assert any(t["status"] in ("tracking", "uncertain") for t in tools), "never locked"
assert j["tracking"]["tip_error_mm_mean"] is None, j["tracking"]["tip_error_mm_mean"]
PY

# Errors: exit 2, one line naming the cause, no output file.
expect_exit 2 "$SARPD" track "$WORK/no-such-dataset" --out "$WORK/bad.json"
expect_stderr_contains "$WORK/no-such-dataset"
expect_stderr_contains "not a dataset folder"
expect_one_line_stderr
expect_exit 2 "$SARPD" track "$DS" --out "$WORK/bad.json" --eyes left
expect_stderr_contains "--eyes"
expect_stderr_contains "'left'"
expect_one_line_stderr
expect_exit 2 "$SARPD" track "$DS" --out "$WORK/bad.json" --max-frames -1
expect_stderr_contains "--max-frames"
expect_one_line_stderr
[ ! -e "$WORK/bad.json" ] || fail "a failed track wrote its --out"
expect_exit 2 "$SARPD" track "$DS" --out "$WORK/no-such-folder/t.json" --max-frames 3
expect_stderr_contains "--out"
expect_stderr_contains "$WORK/no-such-folder/t.json"
expect_one_line_stderr
[ ! -e "$WORK/no-such-folder" ] || fail "a failed track created the --out folder"

# The tracker's rate.
expect_exit 0 "$SARPD" bench track --frames 20 --distinct 20 --json
[ "$(wc -l <"$WORK/out")" -eq 1 ] || fail "bench track --json printed $(wc -l <"$WORK/out") lines"
python3 - "$WORK/out" <<'PY' || fail "bench track --json: $(cat "$WORK/out")"
import json, sys
j = json.loads(open(sys.argv[1]).read())
assert j["template_hz"] > 0, j["template_hz"]
assert j["track_hz"] > 0, j["track_hz"]
assert j["tools"] == 2, j["tools"]
assert isinstance(j["threads"], int) and j["threads"] >= 1, j["threads"]
assert j["size"] == "720x576", j["size"]
print(f"bench: track {j['track_hz']:.1f} Hz, templates {j['template_hz']:.1f} Hz, "
      f"{j['threads']} threads")
PY
expect_exit 2 "$SARPD" bench track --size 0x5
expect_stderr_contains "--size"
expect_stderr_contains "0x5"
expect_one_line_stderr
echo "track: ok"
