# `sarpd bench render`: one JSON object with the frame rates, at a small size so it stays quick;
# bad sizes and files exit 2 with one line on stderr. Skipped (with a message) until the sarpd
# program registers the render commands (src/apps/render_commands.cpp, addRenderCommands).
source "$(dirname "$0")/../lib/assert.sh"

XML="$DATA/davinci-tooltrack/out_camera_data.xml"

# (CLI11 answers --help for an unknown subcommand with the top-level help and exit 0, so look for
# an option of `bench render` in the help text.)
if ! "$SARPD" bench render --help 2>/dev/null | grep -qF -- "--canvas-scale"; then
  echo "render: skipped: this sarpd has no 'bench render' (addRenderCommands not registered)"
  exit 0
fi

expect_exit 0 "$SARPD" bench render --size 360x288 --frames 3 --warmup 1 --json --calibration "$XML"
[ "$(wc -l <"$WORK/out")" -eq 1 ] || fail "expected one JSON line: $(cat "$WORK/out")"
for key in passthrough_fps ar_fps ratio ar_latency_ms passthrough_latency_ms gl_renderer size; do
  expect_stdout_contains "\"$key\""
done
expect_stdout_contains '"size":"360x288"'
expect_stdout_contains 'scaled'

expect_exit 0 "$SARPD" bench render --size 720x576 --frames 2 --warmup 0 --json --calibration "$XML"
expect_stdout_contains '"calibration":"recorded da Vinci rig"'

expect_exit 2 "$SARPD" bench render --size 19x --calibration "$XML"
expect_stderr_contains "--size"
expect_one_line_stderr
expect_exit 2 "$SARPD" bench render --frames 0 --calibration "$XML"
expect_one_line_stderr
expect_exit 2 "$SARPD" bench render --calibration "$WORK/missing.xml"
expect_stderr_contains "missing.xml"
expect_one_line_stderr
echo "render: ok"
