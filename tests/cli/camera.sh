# `sarpd camera convert` and `sarpd camera show`: the da Vinci calibration, the ROS fixtures, and
# bad files (exit 2, one line on stderr naming the file and the field).
source "$(dirname "$0")/../lib/assert.sh"

XML="$DATA/davinci-tooltrack/out_camera_data.xml"

expect_exit 0 "$SARPD" camera --help
expect_stdout_contains "convert"
expect_stdout_contains "show"

# OpenCV stereo file, T in mm: baseline 5.473 mm, left fx 854.735.
expect_exit 0 "$SARPD" camera show "$XML"
expect_stdout_contains "fx 854.7354472"
expect_stdout_contains "plumb_bob k1 -0.2333884677"
expect_stdout_contains "baseline: 0.00547323811 m"
expect_stdout_contains "T_right_left"
expect_exit 0 "$SARPD" camera show "$XML" --unit m
expect_stdout_contains "baseline: 5.47323811 m"
expect_exit 0 "$SARPD" camera show "$XML" --json
expect_stdout_contains '"baseline_m": 0.005473238'
expect_stdout_contains '"format": "opencv_stereo"'

# An OpenCV YAML stereo file (recognised by its %YAML:1.0 header), T in mm.
cat >"$WORK/stereo.yml" <<'YML'
%YAML:1.0
---
image_Width: 640
image_Height: 480
M1: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 500., 0., 320., 0., 501., 240., 0., 0., 1. ]
D1: !!opencv-matrix
   rows: 1
   cols: 8
   dt: d
   data: [ -0.1, 0.01, 0., 0., 0., 0.02, 0., 0. ]
M2: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 502., 0., 321., 0., 503., 241., 0., 0., 1. ]
D2: !!opencv-matrix
   rows: 4
   cols: 1
   dt: d
   data: [ -0.2, 0.03, 0.001, 0.002 ]
R: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1., 0., 0., 0., 1., 0., 0., 0., 1. ]
T: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ -3., 0., -4. ]
YML
expect_exit 0 "$SARPD" camera show "$WORK/stereo.yml"
expect_stdout_contains "D: rational_polynomial k1 -0.1 k2 0.01"
expect_stdout_contains "D: plumb_bob k1 -0.2 k2 0.03 p1 0.001 p2 0.002 k3 0"
expect_stdout_contains "baseline: 0.005 m"

# The camera_calibration fixture.
expect_exit 0 "$SARPD" camera show "$DATA/camera/davinci_left.yaml"
expect_stdout_contains "camera_name: davinci_endoscope/left"
expect_stdout_contains "fx 854.73545"
expect_exit 0 "$SARPD" camera show "$DATA/camera/davinci_right.yaml" --json
expect_stdout_contains '"format": "ros_camera_info"'
expect_stdout_contains '-5.25354'

# convert writes left.yaml and right.yaml that show reads back with full precision.
expect_exit 0 "$SARPD" camera convert --opencv "$XML" --out "$WORK/rig"
[ -f "$WORK/rig/left.yaml" ] || fail "convert wrote no left.yaml"
[ -f "$WORK/rig/right.yaml" ] || fail "convert wrote no right.yaml"
expect_exit 0 "$SARPD" camera show "$WORK/rig/left.yaml"
expect_stdout_contains "camera_name: left"
expect_stdout_contains "fx 854.7354472"
expect_exit 0 "$SARPD" camera show "$WORK/rig/right.yaml"
expect_stdout_contains "fx 846.5308947"

# Bad files: exit 2 and one line naming file and field.
sed 's/854.73545,   0.     , 319.27086,/854.73545, 319.27086,/' "$DATA/camera/davinci_left.yaml" \
  >"$WORK/bad.yaml"
expect_exit 2 "$SARPD" camera show "$WORK/bad.yaml"
expect_one_line_stderr
expect_stderr_contains "bad.yaml: camera_matrix.data: expected 9 numbers, got 8 (rows: 3, cols: 3)"

sed 's|</M1>|</M3>|' "$XML" >"$WORK/bad.xml"
expect_exit 2 "$SARPD" camera show "$WORK/bad.xml"
expect_one_line_stderr
expect_stderr_contains "bad.xml: malformed OpenCV FileStorage file"

sed 's/9.9969412242060196e-01/8.9969412242060196e-01/' "$XML" >"$WORK/bent.xml"
expect_exit 2 "$SARPD" camera convert --opencv "$WORK/bent.xml" --out "$WORK/bent"
expect_one_line_stderr
expect_stderr_contains "bent.xml: R.data: not a rotation matrix"

expect_exit 2 "$SARPD" camera show "$WORK/missing.yaml"
expect_one_line_stderr
expect_stderr_contains "missing.yaml: cannot open file"

touch "$WORK/blocker"
expect_exit 2 "$SARPD" camera convert --opencv "$XML" --out "$WORK/blocker"
expect_one_line_stderr
expect_stderr_contains "blocker: cannot create the output directory"

expect_exit 2 "$SARPD" camera show "$WORK/calibration.txt"
expect_one_line_stderr
expect_exit 2 "$SARPD" camera show "$XML" --unit inch
expect_exit 2 "$SARPD" camera convert --out "$WORK/x"
echo "camera: ok"
