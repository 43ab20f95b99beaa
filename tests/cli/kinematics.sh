# `sarpd kinematics`: list, fk and ik against numbers computed here independently (a small
# modified-DH implementation in Python written from docs/kinematics.md), and every error path.
source "$(dirname "$0")/../lib/assert.sh"

command -v python3 >/dev/null || fail "python3 is needed to check the JSON output"

# Reference FK: T_{i-1,i} = RotX(alpha) TransX(a) RotZ(theta) TransZ(d), Classic arm + LND400006.
cat >"$WORK/ref.py" <<'PY'
import json, math, re, sys

def dh(alpha, a, theta, d):
    ca, sa, ct, st = math.cos(alpha), math.sin(alpha), math.cos(theta), math.sin(theta)
    rx = [[1, 0, 0, 0], [0, ca, -sa, 0], [0, sa, ca, 0], [0, 0, 0, 1]]
    tx = [[1, 0, 0, a], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
    rz = [[ct, -st, 0, 0], [st, ct, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
    tz = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, d], [0, 0, 0, 1]]
    return mul(mul(mul(rx, tx), rz), tz)

def mul(A, B):
    return [[sum(A[i][k] * B[k][j] for k in range(4)) for j in range(4)] for i in range(4)]

def fk(q, d3_offset=-0.4318, d4=0.4162, a6=0.0091):
    p = math.pi / 2
    T = [[1 if i == j else 0 for j in range(4)] for i in range(4)]
    for alpha, a, theta, d in [(p, 0, q[0] + p, 0), (-p, 0, q[1] - p, 0), (p, 0, 0, q[2] + d3_offset),
                               (0, 0, q[3], d4), (-p, 0, q[4] - p, 0), (-p, a6, q[5] - p, 0)]:
        T = mul(T, dh(alpha, a, theta, d))
    tip = [[0, -1, 0, 0], [0, 0, 1, 0], [-1, 0, 0, 0], [0, 0, 0, 1]]
    return mul(T, tip)

def quaternion(R):  # (x, y, z, w) from the largest of the four diagonal combinations
    t = [1 + R[0][0] + R[1][1] + R[2][2], 1 + R[0][0] - R[1][1] - R[2][2],
         1 - R[0][0] + R[1][1] - R[2][2], 1 - R[0][0] - R[1][1] + R[2][2]]
    k = t.index(max(t))
    s = 2 * math.sqrt(t[k])
    if k == 0:
        return [(R[2][1] - R[1][2]) / s, (R[0][2] - R[2][0]) / s, (R[1][0] - R[0][1]) / s, s / 4]
    if k == 1:
        return [s / 4, (R[0][1] + R[1][0]) / s, (R[0][2] + R[2][0]) / s, (R[2][1] - R[1][2]) / s]
    if k == 2:
        return [(R[0][1] + R[1][0]) / s, s / 4, (R[1][2] + R[2][1]) / s, (R[0][2] - R[2][0]) / s]
    return [(R[0][2] + R[2][0]) / s, (R[1][2] + R[2][1]) / s, s / 4, (R[1][0] - R[0][1]) / s]

def close(A, B, tol):
    return all(abs(A[i][j] - B[i][j]) <= tol for i in range(4) for j in range(4))

cmd = sys.argv[1]
if cmd == "pose":  # print x,y,z,qx,qy,qz,qw of fk(q)
    T = fk([float(v) for v in sys.argv[2].split(",")])
    print(",".join(repr(v) for v in [T[0][3], T[1][3], T[2][3]] + quaternion(T)))
    sys.exit(0)
out = json.load(sys.stdin)
if cmd == "fk":  # compare T_base_tip and the links with the reference
    q = [float(v) for v in sys.argv[2].split(",")]
    want = fk(q)
    assert close(out["T_base_tip"], want, 1e-12), (out["T_base_tip"], want)
    assert close(out["links"]["tip"], want, 1e-12)
    names = ["outer_yaw", "outer_pitch", "insertion", "roll", "wrist_pitch", "wrist_yaw", "tip", "jaw_1", "jaw_2"]
    assert sorted(out["links"]) == sorted(names), sorted(out["links"])
    # the pitch point is on the shaft line through the RCM, |p| = q3 - 0.0156 from it
    p = [out["links"]["wrist_pitch"][i][3] for i in range(3)]
    assert abs(math.sqrt(sum(v * v for v in p)) - (q[2] - 0.0156)) < 1e-12, p
    assert out["joints"] == q
    assert out["outside_limits"] == [], out["outside_limits"]
elif cmd == "jaw":  # straight tool, jaw 0.6: tips at p_tip + l (+-sin 0.3, 0, -cos 0.3)
    l, h, z = 0.0102, 0.3, -(0.1 - 0.0156 + 0.0091)
    for name, s in [("jaw_1", 1), ("jaw_2", -1)]:
        got, want = out["jaw_tips"][name], [s * l * math.sin(h), 0, z - l * math.cos(h)]
        assert all(abs(g - w) < 1e-12 for g, w in zip(got, want)), (name, got, want)
    assert "tip_flat" in out["keypoints"] and "shaft_centre" in out["keypoints"]
elif cmd == "ik":  # the joints come back, the pose is reached
    q = [float(v) for v in sys.argv[2].split(",")]
    assert out["status"] == "ok", out
    assert all(abs(a - b) < 1e-6 for a, b in zip(out["joints"], q)), (out["joints"], q)
    assert out["position_error_m"] < 1e-9 and out["rotation_error_rad"] < 1e-9, out
    assert close(out["T_base_tip"], fk(q), 1e-9)
elif cmd == "status":
    assert out["status"] == sys.argv[2], out
    assert len(out["joints"]) == 6
    if sys.argv[2] == "clamped":
        assert out["position_error_m"] > 0.01, out
elif cmd == "same":  # T_base_tip equal to the one in file argv[2]
    other = json.load(open(sys.argv[2]))
    assert close(out["T_base_tip"], other["T_base_tip"], 0.0), (out["T_base_tip"], other["T_base_tip"])
elif cmd == "ecm":  # the ECM's tip and links against a chain built here from dVRK's ECM.json
    q = [float(v) for v in sys.argv[2].split(",")]
    text = re.sub(r"//[^\n]*", "", re.sub(r"/\*.*?\*/", "", open(sys.argv[3]).read(), flags=re.S))
    def snap(v):  # dVRK's parser: within 1e-4 of a multiple of pi/4 is that multiple
        k = round(v / (math.pi / 4)) * (math.pi / 4)
        return k if abs(v - k) <= 1e-4 else v
    T = [[1 if i == j else 0 for j in range(4)] for i in range(4)]
    names = []
    for link, qi in zip(json.loads(text)["DH"]["links"], q):
        if link["type"] == "revolute":
            theta, d = snap(link["theta"]) + snap(link["offset"]) + qi, link["D"]
        else:
            theta, d = snap(link["theta"]), link["D"] + link["offset"] + qi
        T = mul(T, dh(snap(link["alpha"]), link["A"], theta, d))
        names.append(link["name"])
        assert close(out["links"][link["name"]], T, 1e-12), link["name"]
    assert close(out["T_base_tip"], T, 1e-12), (out["T_base_tip"], T)
    assert sorted(out["links"]) == sorted(names), sorted(out["links"])
    # the shaft passes through the RCM: the tip is q3 + 0.0007 m from it, along the tip's z
    p = [T[i][3] for i in range(3)]
    assert abs(math.sqrt(sum(v * v for v in p)) - (q[2] + 0.0007)) < 1e-12, p
    assert abs(out["tip_distance_m"] - (q[2] + 0.0007)) < 1e-12, out["tip_distance_m"]
    assert out["outside_limits"] == sys.argv[4:], out["outside_limits"]
elif cmd == "list":
    assert [a["name"] for a in out["arms"]] == ["PSM-Classic", "PSM-Si"], out
    assert out["ecms"] == ["ECM-Classic"], out
    tools = [t["name"] for t in out["tools"]]
    assert "LND400006" in tools and "LND420006" in tools, tools
    assert "LARGE_NEEDLE_DRIVER_400006" in out["tools"][tools.index("LND400006")]["aliases"]
print("ok")
PY
ref() { python3 "$WORK/ref.py" "$@" <"$WORK/out" >/dev/null || fail "check '$*' failed on: $(head -c 3000 "$WORK/out")"; }

# --- list
expect_exit 0 "$SARPD" kinematics list
expect_stdout_contains "PSM-Classic"
expect_stdout_contains "LND420006"
expect_exit 0 "$SARPD" kinematics list --json
ref list

# --- fk against hand values and the Python reference
Q=0.3,-0.2,0.15,0.7,0.4,-0.5
expect_exit 0 "$SARPD" kinematics fk --arm PSM-Classic --tool LND400006 --joints "$Q" --json
ref fk "$Q"
cp "$WORK/out" "$WORK/builtin.json"
# negative first value as a separate argument
expect_exit 0 "$SARPD" kinematics fk --arm PSM-Classic --tool LND400006 --joints -0.3,0.2,0.12,-1,0.1,0.2 --json
ref fk -0.3,0.2,0.12,-1,0.1,0.2
# straight down, hand-computed (psm_test.cpp): tip at (0, 0, -0.0935), R = [0 1 0; 1 0 0; 0 0 -1]
expect_exit 0 "$SARPD" kinematics fk --arm PSM-Classic --tool LARGE_NEEDLE_DRIVER:400006 --joints 0,0,0.1,0,0,0 --jaw 0.6 --json
python3 -c '
import json, sys
T = json.load(sys.stdin)["T_base_tip"]
want = [[0, 1, 0, 0], [1, 0, 0, 0], [0, 0, -1, -0.0935], [0, 0, 0, 1]]
assert all(abs(T[i][j] - want[i][j]) < 1e-12 for i in range(4) for j in range(4)), T
' <"$WORK/out" || fail "straight-down FK differs from the hand values: $(cat "$WORK/out")"
ref jaw
# readable summary
expect_exit 0 "$SARPD" kinematics fk --joints "$Q"
expect_stdout_contains "T_base_tip"
expect_stdout_contains "wrist_pitch"
# FK outside the limits still runs, and says which joints are out
expect_exit 0 "$SARPD" kinematics fk --joints 1.7,0,0.1,0,1.5,0 --jaw 2 --json
python3 -c 'import json, sys; o = json.load(sys.stdin); assert o["outside_limits"] == ["outer_yaw", "wrist_pitch", "jaw"], o["outside_limits"]' \
  <"$WORK/out" || fail "outside_limits wrong: $(cat "$WORK/out")"
expect_exit 0 "$SARPD" kinematics fk --joints 1.7,0,0.1,0,0,0
expect_stdout_contains "note: outside the limits: outer_yaw"

# --- the same chain from dVRK-format files
expect_exit 0 "$SARPD" kinematics fk --arm-file "$DATA/dvrk/kinematic/psm-classic.json" \
  --tool-file "$DATA/dvrk/tool/LARGE_NEEDLE_DRIVER_400006.json" --joints "$Q" --json
ref same "$WORK/builtin.json"
expect_exit 0 "$SARPD" kinematics fk --psm-file "$DATA/dvrk/arm/psm-large-needle-driver.json" --joints "$Q" --json
ref same "$WORK/builtin.json"

# --- ik: round trip through the Python reference pose
POSE=$(python3 "$WORK/ref.py" pose "$Q")
expect_exit 0 "$SARPD" kinematics ik --arm PSM-Classic --tool LND400006 --pose "$POSE" --seed 0.29,-0.21,0.14,0.71,0.41,-0.49 --json
ref ik "$Q"
expect_exit 0 "$SARPD" kinematics ik --pose "$POSE" --seed 0.29,-0.21,0.14,0.71,0.41,-0.49
expect_stdout_contains "status: ok"
# out of reach (half a metre below the RCM): clamped at full insertion
expect_exit 0 "$SARPD" kinematics ik --pose 0,0,-0.5,0.7071068,0.7071068,0,0 --json
ref status clamped

# --- ecm: the endoscope arm
ECM_JSON="$DATA/dvrk-kinematics/ECM.json"
expect_exit 0 "$SARPD" kinematics ecm --joints 0.3,-0.2,0.05,0.4 --json
ref ecm 0.3,-0.2,0.05,0.4 "$ECM_JSON"
expect_exit 0 "$SARPD" kinematics ecm --ecm-file "$ECM_JSON" --joints -1.2,0.9,0.2,-1.5 --json
ref ecm -1.2,0.9,0.2,-1.5 "$ECM_JSON"
expect_exit 0 "$SARPD" kinematics ecm --joints 0,1.3,0.3,0 --json
ref ecm 0,1.3,0.3,0 "$ECM_JSON" pitch insertion
expect_exit 0 "$SARPD" kinematics ecm --joints 0,0,0.1,0
expect_stdout_contains "ECM-Classic, joints 0.000000 0.000000 0.100000 0.000000"
expect_stdout_contains "0.100700 m along the shaft"
expect_exit 0 "$SARPD" kinematics list
expect_stdout_contains "ECM-Classic"

# --- errors: exit 2 and one line on stderr naming the problem
expect_error() {
  local want="$1"; shift
  expect_exit 2 "$SARPD" "$@"
  expect_one_line_stderr
  expect_stderr_contains "$want"
}
expect_error 'unknown arm "ECM"' kinematics fk --arm ECM --joints "$Q"
expect_error "PSM-Si" kinematics fk --arm ECM --joints "$Q"
expect_error 'unknown tool "SCALPEL"' kinematics fk --tool SCALPEL --joints "$Q"
expect_error "LND400006" kinematics ik --tool SCALPEL --pose "$POSE"
expect_error "--joints: expected 6 comma-separated numbers, got 5" kinematics fk --joints 0,0,0.1,0,0
expect_error "--joints: value 3 (\"nan\") is not finite" kinematics fk --joints 0,0,nan,0,0,0
expect_error "--joints: value 2 (\"abc\") is not a number" kinematics fk --joints 0,abc,0.1,0,0,0
expect_error "--seed: expected 6" kinematics ik --pose "$POSE" --seed 1,2
expect_error "--pose: expected 7" kinematics ik --pose 0,0,-0.1,0,0,0
expect_error "has norm 2.000000, expected 1" kinematics ik --pose 0,0,-0.1,0,0,0,2
expect_error "--pose: value 1 (\"inf\") is not finite" kinematics ik --pose inf,0,-0.1,0,0,0,1
expect_error "no-such.json: cannot open file" kinematics fk --arm-file "$WORK/no-such.json" --tool LND400006 --joints "$Q"
echo '{"DH": {"convention": "modified", "joints": [' >"$WORK/broken.json"
expect_error "broken.json: malformed JSON" kinematics fk --arm-file "$WORK/broken.json" --tool LND400006 --joints "$Q"
sed 's/"prismatic"/"slider"/' "$DATA/dvrk/kinematic/psm-classic.json" >"$WORK/PSM.json"
expect_error 'PSM.json: DH.joints[2].type: expected "revolute" or "prismatic", got "slider"' \
  kinematics fk --arm-file "$WORK/PSM.json" --tool LND400006 --joints "$Q"
sed 's/"jaw"/"claw"/' "$DATA/dvrk/tool/LARGE_NEEDLE_DRIVER_400006.json" >"$WORK/tool.json"
expect_error "tool.json: jaw: missing" kinematics fk --tool-file "$WORK/tool.json" --joints "$Q"
expect_error "give --arm or --arm-file, not both" kinematics fk --arm PSM-Si --arm-file "$WORK/PSM.json" --joints "$Q"
expect_error "--arm-file needs --tool or --tool-file" kinematics fk --arm-file "$DATA/dvrk/kinematic/psm-classic.json" --joints "$Q"
expect_error "unknown ECM 'ECM-Si'; built-in ECMs: ECM-Classic" kinematics ecm --ecm ECM-Si --joints 0,0,0.1,0
expect_error "--joints: expected 4 comma-separated numbers, got 6" kinematics ecm --joints "$Q"
expect_error "give --ecm or --ecm-file, not both" kinematics ecm --ecm ECM-Classic --ecm-file "$ECM_JSON" --joints 0,0,0.1,0
sed 's/"prismatic"/"revolute"/' "$ECM_JSON" >"$WORK/ECM.json"
expect_error "joint 3 (insertion): expected a prismatic joint, got revolute" kinematics ecm --ecm-file "$WORK/ECM.json" --joints 0,0,0.1,0
expect_error "DH.links: expected 4 joints (yaw, pitch, insertion, roll), got 6" kinematics ecm --ecm-file "$DATA/dvrk/arm/psm-large-needle-driver.json" --joints 0,0,0.1,0
# usage errors are CLI11's: exit 2
expect_exit 2 "$SARPD" kinematics fk --arm PSM-Classic
expect_exit 2 "$SARPD" kinematics
echo "kinematics: ok"
