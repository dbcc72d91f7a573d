#!/usr/bin/env bash
# docs/CLI.md is what `needlelab --help-markdown` prints today (not stale), and it names every
# command of the program's help.
# Usage: cli_reference_test.sh NEEDLELAB SOURCE_DIR WORK_DIR
set -euo pipefail
nl="$1"; src="$2"; work="$3"
rm -rf "$work" && mkdir -p "$work"
"$nl" --help-markdown > "$work/CLI.md"
status=0
if ! cmp -s "$src/docs/CLI.md" "$work/CLI.md"; then
  echo "stale: docs/CLI.md differs from what needlelab --help-markdown prints now; run bash .ci/cli-reference"
  diff -u "$src/docs/CLI.md" "$work/CLI.md" | head -40 || true
  status=1
fi
# Every command the program's own help lists has its section (the generator walks the table).
commands=$("$nl" --help | awk '/^Subcommands:/ {on = 1; next} on && /^  [a-z]/ {print $1}')
[ -n "$commands" ] || { echo "no commands found in needlelab --help"; exit 1; }
for c in $commands; do
  grep -qx "## needlelab $c" "$work/CLI.md" || { echo "docs/CLI.md has no section for '$c'"; status=1; }
done
exit $status
