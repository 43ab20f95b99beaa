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

# --help gives each option's default from the code (CLI11's capture_default_str: "--delay FLOAT=1"),
# not typed into its text: no command's help says "default" followed by a value.
subcommands() { sed -n '/^Subcommands:/,$p' "$WORK/out" | awk 'NR > 1 && NF { print $1 }'; }
expect_exit 0 "$SARPD" --help
commands=()
for top in $(subcommands); do
  commands+=("$top")
  expect_exit 0 "$SARPD" "$top" --help
  for sub in $(subcommands); do commands+=("$top $sub"); done
done
[ "${#commands[@]}" -ge 20 ] || fail "found only ${#commands[@]} commands in --help: ${commands[*]}"
for c in "${commands[@]}"; do
  # shellcheck disable=SC2086  # "$c" is a command and its subcommand
  expect_exit 0 "$SARPD" $c --help
  if grep -nE '\(default\)|default:? [0-9]' "$WORK/out"; then
    fail "'sarpd $c --help' types a default into an option's text instead of showing the code's"
  fi
done
expect_exit 0 "$SARPD" demo --help
expect_stdout_matches '^ +--delay FLOAT=1 '
expect_stdout_matches '^ +--seed UINT=1 '
expect_stdout_matches '^ +--world TEXT=realistic '

expect_exit 2 "$SARPD" no-such-command
expect_one_line_stderr
expect_exit 2 "$SARPD"
expect_one_line_stderr

# Every command that takes a random seed refuses a negative one (CLI11 alone would wrap it).
expect_exit 2 "$SARPD" view --seed -3
expect_stderr_contains "--seed"
expect_one_line_stderr
echo "program: ok"
