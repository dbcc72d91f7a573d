#!/usr/bin/env bash
# The translations are current: lupdate over ui/ finds no string missing from
# resources/translations/*.ts and none there that the code no longer has (the .ts files are
# what `cmake --build --preset dev --target update_translations` leaves).
# Usage: translations_test.sh LUPDATE SOURCE_DIR WORK_DIR
set -euo pipefail
lupdate="$1"; src="$2"; work="$3"
rm -rf "$work" && mkdir -p "$work"
status=0
shopt -s nullglob
files=("$src"/resources/translations/*.ts)
[ "${#files[@]}" -gt 0 ] || { echo "no .ts files in resources/translations"; exit 1; }
for ts in "${files[@]}"; do
  copy="$work/$(basename "$ts")"
  cp "$ts" "$copy"
  "$lupdate" -locations none -no-obsolete -silent "$src/ui" -ts "$copy" 2> "$work/lupdate.log" ||
    { cat "$work/lupdate.log"; exit 1; }
  if ! cmp -s "$ts" "$copy"; then
    echo "stale: $(basename "$ts") differs from what lupdate finds in ui/ now;" \
         "run cmake --build --preset dev --target update_translations and translate the new strings"
    diff -u "$ts" "$copy" | head -40 || true
    status=1
  fi
  # A translation that lost a placeholder (%1) shows a wrong message: refused.
  python3 - "$ts" <<'PY' || status=1
import re, sys, xml.etree.ElementTree as ET
bad = 0
for m in ET.parse(sys.argv[1]).getroot().iter('message'):
    src, tr = m.findtext('source') or '', m.find('translation')
    if tr is None or tr.get('type') == 'unfinished' or not tr.text:
        continue
    if sorted(re.findall(r'%\d', src)) != sorted(re.findall(r'%\d', tr.text)):
        print(f'{sys.argv[1]}: placeholders differ: {src!r} -> {tr.text!r}')
        bad += 1
sys.exit(1 if bad else 0)
PY
done
exit $status
