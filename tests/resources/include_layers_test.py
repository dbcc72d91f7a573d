#!/usr/bin/env python3
"""No include runs upwards: core/ includes only core/, app/ (the command line) core/ and
app/, ui/ (the window) core/ and ui/. app/ and ui/ meet only in core/ (for example
core/session/gui_hooks.h, the link-time seam through which the executable gets the window).

Usage: include_layers_test.py SOURCE_DIR. Prints every offending include with its file and
line and exits 1 if there is one.
"""
import pathlib
import re
import sys

ALLOWED = {"core": {"core"}, "app": {"core", "app"}, "ui": {"core", "ui"}}
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')


def main(root: pathlib.Path) -> int:
    # Every header of the three layers, by the paths it can be included as (relative to its
    # layer's root, which is each layer's include directory, or to the including file).
    owner = {}
    for layer in ALLOWED:
        for h in (root / layer).rglob("*.h"):
            owner.setdefault(str(h.relative_to(root / layer)), set()).add(layer)
    bad = []
    checked = 0
    for layer, allowed in ALLOWED.items():
        for src in sorted((root / layer).rglob("*")):
            if src.suffix not in (".h", ".cpp"):
                continue
            for n, line in enumerate(src.read_text(encoding="utf-8").splitlines(), 1):
                m = INCLUDE.match(line)
                if not m:
                    continue
                checked += 1
                name = m.group(1)
                if (src.parent / name).is_file() and (src.parent / name).resolve().is_relative_to((root / layer).resolve()):
                    continue  # beside the including file, in its own layer
                layers = owner.get(name, set())
                if layers and not layers & allowed:
                    bad.append(f"{src.relative_to(root)}:{n}: {layer}/ includes \"{name}\" of "
                               f"{'/'.join(sorted(layers))}/ (allowed: {', '.join(sorted(allowed))})")
    for b in bad:
        print(b)
    print(f"{checked} includes checked, {len(bad)} upwards")
    return 1 if bad or checked == 0 else 0


if __name__ == "__main__":
    sys.exit(main(pathlib.Path(sys.argv[1])))
