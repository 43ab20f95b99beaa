# The sarpd program itself: --help, --version, unknown subcommands.
source "$(dirname "$0")/../lib/assert.sh"

expect_exit 0 "$SARPD" --help
expect_stdout_contains "predictive display"

expect_exit 0 "$SARPD" --version
expect_stdout_contains "sarpd 0."

expect_exit 2 "$SARPD" no-such-command
expect_exit 2 "$SARPD"
echo "program: ok"
