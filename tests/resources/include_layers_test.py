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
                # As the compiler looks: beside the including file, then in each layer's
                # include directory; the layer is where the header lands ("../ui/x.h" too).
                candidates = [src.parent / name] + [root / l / name for l in ALLOWED]
                found = next((c.resolve() for c in candidates if c.is_file()), None)
                if found is None:
                    continue  # a system or library header
                landed = {l for l in ALLOWED if found.is_relative_to((root / l).resolve())}
                if landed and not landed & allowed:
                    bad.append(f"{src.relative_to(root)}:{n}: {layer}/ includes \"{name}\" of "
                               f"{'/'.join(sorted(landed))}/ (allowed: {', '.join(sorted(allowed))})")
    for b in bad:
        print(b)
    print(f"{checked} includes checked, {len(bad)} upwards")
    return 1 if bad or checked == 0 else 0


if __name__ == "__main__":
    sys.exit(main(pathlib.Path(sys.argv[1])))
