"""Tabulates the bevel-rotation studies of .ci/bevel_results as markdown (issue 28).

Usage: bevel_table.py OUT_DIR DEFLECTION_FILE, where OUT_DIR holds the studies
<entry>-<steering>/summary.csv and DEFLECTION_FILE lines "depth y_plain y_turned".
"""
import csv
import os
import statistics
import sys

out, deflection_file = sys.argv[1], sys.argv[2]
STEERINGS = [("shape", "shape manipulation (insert, base, template)"),
             ("bevel", "bevel steering (insert, bevel)"),
             ("hybrid", "hybrid (insert, base, template, bevel)")]
ENTRIES = [("free", "free entry"), ("hole", "through the nearest hole"),
           ("shifted", "through the nearest hole, rows 1.5 mm lower"),
           ("drift", "through the nearest hole, gland drifting 3 mm (grid-drift)")]


def rows(entry, steering):
    with open(os.path.join(out, f"{entry}-{steering}", "summary.csv"), newline="") as f:
        return list(csv.DictReader(f))


def p50max(values, digits=1):
    return f"{statistics.median(values):.{digits}f} / {max(values):.{digits}f}"


print("| Entry | Steering | Task | Controller | Reached | Final error p50 / max [mm] "
      "| P base p50 / max [%] | P template p50 / max [%] | Flips p50 / max | λ min |")
print("|---|---|---|---|---|---|---|---|---|---|")
tables = {}
for entry, entry_label in ENTRIES:
    for steering, steering_label in STEERINGS:
        data = rows(entry, steering)
        tables[entry, steering] = data
        groups = {}
        for r in data:
            groups.setdefault((r["task"], r["controller"]), []).append(r)
        for (task, controller), g in groups.items():
            reached = sum(int(r["success"]) for r in g)
            err = [float(r["final_err_mm"]) for r in g]
            pb = [float(r["p_base"]) for r in g]
            pt = [float(r["p_template"]) for r in g]
            flips = [int(r.get("flips") or 0) for r in g]
            lam = min(float(r["min_stretch"]) for r in g)
            print(f"| {entry_label} | {steering_label} | {task} | {controller} | {reached}/{len(g)} "
                  f"| {p50max(err, 2)} | {p50max(pb)} | {p50max(pt)} "
                  f"| {statistics.median(flips):.0f} / {max(flips)} | {lam:.3f} |")

# Per target through the hole: what the straight insertion misses by, what the bevel can
# bend at that depth, and which steering reached it (point stabilisation, mech+50).
deflection = {}
with open(deflection_file) as f:
    for line in f:
        d, plain, turned = line.split()
        deflection[float(d)] = (float(plain), float(turned))


def pick(entry, steering, target):
    for r in tables[entry, steering]:
        if r["target"] == target and r["task"] == "point" and r["controller"] == "mech+50":
            return r
    return None


def per_target(entry):
  for r in sorted(tables[entry, "shape"], key=lambda r: (float(r["depth_mm"]), int(r["target"]))):
    if r["task"] != "point" or r["controller"] != "mech+50":
        continue
    depth = float(r["depth_mm"])
    plain, turned = deflection[min(deflection, key=lambda d: abs(d - depth))]
    y_entry = float(r["y_entry_mm"])
    y_goal = float(r["deflection_mm"])
    e = y_goal - (y_entry + plain)
    cells = []
    for steering, _ in STEERINGS:
        s = pick(entry, steering, r["target"])
        cells.append(f"{float(s['final_err_mm']):.2f}{' ✓' if s['success'] == '1' else ''}")
    print(f"| {r['target']} | {depth:.2f} | {e:+.2f} | {plain:.2f} | {turned - plain:.2f} | "
          + " | ".join(cells) + " |")


for entry, entry_label in ENTRIES[1:3]:
  print()
  print(f"Per target, {entry_label} (point stabilisation, controller mech+50): the "
      "straight insertion's miss e (y_goal − the hole's straight tip; > 0: the target lies "
      "toward +y, against the bevel), the bevel's own deflection δ at that depth (the straight "
      "insertion's tip below the entry) and the band 2|δ| a bevel turned from the skin could add "
      "toward +y; then the final error of each steering (reached: ≤ 0.25 mm).")
  print()
  print("| Target | Depth [mm] | e [mm] | δ [mm] | 2·abs(δ) [mm] | Shape manipulation | Bevel steering | Hybrid |")
  print("|---|---|---|---|---|---|---|---|")
  per_target(entry)
