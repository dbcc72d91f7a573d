#!/usr/bin/env bash
# Makes the manual page needlelab.1.gz from the command table's help: help2man over
# `needlelab --help` (synopsis, options, the list of commands), packaging/needlelab.h2m (the
# description, exit status, files) and a COMMANDS section with every command's options, read
# from `needlelab COMMAND --help`. Compressed with gzip -9n, as Debian wants.
# Usage: manpage.sh NEEDLELAB NEEDLELAB.H2M OUT.1.gz
set -euo pipefail
nl="$1"; h2m="$2"; out="$3"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export QT_QPA_PLATFORM=offscreen

# One command's --help as roff: paragraphs for its description, a .TP entry per option
# (CLI11 prints the option in the first 30 columns, a longer one on a line of its own); the
# footer, the same for every command, is in EXIT STATUS once.
command_roff() {  # COMMAND
  "$nl" "$1" --help | awk -v cmd="$1" '
    function esc(s) { gsub(/\\/, "\\e", s); sub(/^[.'"'"']/, "\\\\&&", s); return s }
    function opt(s) { s = esc(s); gsub(/-/, "\\-", s); return "\\fB" s "\\fR" }
    /^Usage: / { printf ".PP\nUsage: \\fBneedlelab %s\\fR %s\n", cmd, esc(substr($0, 8 + length(cmd) + 1)); next }
    /^Options:$/ { next }
    /^  -/ {
      line = substr($0, 3)
      if (match(line, /  +/)) { printf ".TP\n%s\n%s\n", opt(substr(line, 1, RSTART - 1)), esc(substr(line, RSTART + RLENGTH)) }
      else { printf ".TP\n%s\n", opt(line) }
      next
    }
    /^   +[^ ]/ { sub(/^ +/, ""); print esc($0); next }
    /^$/ || /^Exit status: / || /^Per-command options: / { next }
    { printf ".PP\n%s\n", esc($0) }'
}

cp "$h2m" "$tmp/needlelab.h2m"
commands=$("$nl" --help | awk '/^Subcommands:/ {on = 1; next} on && /^  [a-z]/ {print $1}')
[ -n "$commands" ] || { echo "manpage.sh: no commands in '$nl --help'" >&2; exit 1; }
{
  echo "[COMMANDS]"
  for c in $commands; do
    echo ".SS \"needlelab $c\""
    command_roff "$c"
  done
} >> "$tmp/needlelab.h2m"
help2man --no-info --section=1 --name="simulate and steer bevel-tip biopsy needles" \
  --version-option=--version --include="$tmp/needlelab.h2m" --output="$tmp/needlelab.1" "$nl"
gzip -9n < "$tmp/needlelab.1" > "$out.tmp"
mv "$out.tmp" "$out"
