#!/usr/bin/env bash
# The desktop entry and the AppStream metainfo pass their validators, and the metainfo's
# release is the project's version.
# Usage: desktop_files_test.sh SOURCE_DIR VERSION
set -euo pipefail
src="$1"; version="$2"
desktop-file-validate "$src/resources/needlelab.desktop"
appstreamcli validate --no-net --explain "$src/resources/io.github.needlelab.NeedleLab.metainfo.xml"
grep -q "<release version=\"$version\"" "$src/resources/io.github.needlelab.NeedleLab.metainfo.xml" || {
  echo "metainfo: no <release version=\"$version\"> (the project's version)"
  exit 1
}
