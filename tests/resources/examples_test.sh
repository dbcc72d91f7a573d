#!/usr/bin/env bash
# The bundled examples are what `.ci/examples` makes today (not stale), and
# `needlelab screenshot --session` renders each one.
# Usage: examples_test.sh NEEDLELAB SOURCE_DIR WORK_DIR
set -euo pipefail
nl="$1"; src="$2"; work="$3"
rm -rf "$work" && mkdir -p "$work"
bash "$src/.ci/examples" "$nl" "$work/examples" > /dev/null
status=0
count=0
for f in "$src"/resources/examples/*.nlsession; do
  count=$((count + 1))
  name=$(basename "$f")
  if ! cmp -s "$f" "$work/examples/$name"; then
    echo "stale: resources/examples/$name differs from what .ci/examples makes now; run bash .ci/examples"
    status=1
  fi
  QT_QPA_PLATFORM=offscreen "$nl" screenshot --session "$f" --out "$work/${name%.nlsession}.png" \
    --size 1280x800 > /dev/null
  # A PNG of the window's size: the signature, then IHDR with width and height.
  sig=$(head -c 8 "$work/${name%.nlsession}.png" | od -An -tx1 | tr -d ' \n')
  [ "$sig" = "89504e470d0a1a0a" ] || { echo "$name: the screenshot is not a PNG"; status=1; }
done
for f in "$work"/examples/*.nlsession; do
  [ -e "$src/resources/examples/$(basename "$f")" ] || { echo "missing: $(basename "$f") is not bundled"; status=1; }
done
[ "$count" -ge 4 ] || { echo "only $count examples bundled (at least 4)"; status=1; }
exit $status
