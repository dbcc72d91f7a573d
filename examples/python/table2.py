#!/usr/bin/env python3
"""The paper's study from Python: every target x task x controller, and Table II's efforts.

Runs the twelve-target study of the bundled prostate phantom (as `needlelab study` does),
prints the effort P of base and template per target and controller, and plots them, one
panel per task and input, to a PNG (matplotlib; no display needed).

    PYTHONPATH=build/release/python python3 examples/python/table2.py --out table2.png
"""

import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import needlelab  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--phantom", help="phantom file (default: the bundled prostate phantom)")
    parser.add_argument("--out", default="table2.png", help="the plot, PNG")
    parser.add_argument("--jobs", type=int, help="worker threads (default: all cores)")
    args = parser.parse_args()

    result = needlelab.study(args.phantom, jobs=args.jobs)
    rows = result.summary
    targets = sorted({r["target"] for r in rows}, key=lambda t: next(r["depth_mm"] for r in rows if r["target"] == t))
    controllers = list(dict.fromkeys(r["controller"] for r in rows))
    tasks = list(dict.fromkeys(r["task"] for r in rows))
    effort = {(r["target"], r["task"], r["controller"]): (r["p_base"], r["p_template"]) for r in rows}

    print("Effort P (%) of base / template per target (by depth), as in the paper's Table II")
    for task in tasks:
        print(f"\n{task}:")
        print("target  " + "".join(f"{c:>18}" for c in controllers))
        for t in targets:
            cells = "".join(f"{effort[t, task, c][0]:>8.2f} /{effort[t, task, c][1]:>7.2f} " for c in controllers)
            print(f"{t:>6}  {cells}")
    ok = sum(r["success"] for r in rows)
    print(f"\n{ok} of {len(rows)} runs reached the goal")

    fig, axes = plt.subplots(len(tasks), 2, figsize=(12, 3.6 * len(tasks)), squeeze=False, sharex=True)
    width = 0.8 / len(controllers)
    x = range(len(targets))
    for i, task in enumerate(tasks):
        for j, name in enumerate(("base", "template")):
            ax = axes[i][j]
            for k, c in enumerate(controllers):
                ax.bar([p + (k - (len(controllers) - 1) / 2) * width for p in x],
                       [effort[t, task, c][j] for t in targets], width, label=c)
            ax.set_title(f"{task} task: {name} effort")
            ax.set_ylabel(f"P {name} (%)")
            ax.set_xticks(list(x))
            ax.set_xticklabels([str(t) for t in targets])
            ax.grid(axis="y", alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("target (ordered by depth)")
    axes[0][0].legend(title="controller", fontsize="small")
    fig.suptitle(f"NeedleLab {needlelab.__version__}: effort per target (simulation)")
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(f"plot written to {args.out}")


if __name__ == "__main__":
    main()
