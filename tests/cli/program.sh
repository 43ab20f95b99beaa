# The sarpd program itself: --help, --version, unknown subcommands.
source "$(dirname "$0")/../lib/assert.sh"

expect_exit 0 "$SARPD" --help
expect_stdout_contains "predictive display"

expect_exit 0 "$SARPD" --version
expect_stdout_contains "sarpd 0."
# The commit it was built from: the checkout's HEAD (the build ran in the same tree), or
# "unknown" when the source is not a git checkout.
if head=$(git -C "$DATA/.." rev-parse --short=12 HEAD 2>/dev/null); then
  expect_stdout_matches "^sarpd [0-9]+\.[0-9]+\.[0-9]+ \(commit ${head}(-dirty)?\)\$"
else
  expect_stdout_matches '^sarpd [0-9]+\.[0-9]+\.[0-9]+ \(commit unknown\)$'
fi

expect_exit 2 "$SARPD" no-such-command
expect_one_line_stderr
expect_exit 2 "$SARPD"
expect_one_line_stderr

# Every command that takes a random seed refuses a negative one (CLI11 alone would wrap it).
expect_exit 2 "$SARPD" view --seed -3
expect_stderr_contains "--seed"
expect_one_line_stderr
echo "program: ok"
