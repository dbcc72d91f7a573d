#!/usr/bin/env python3
"""A control law of your own in Python: insert toward the target, steer its lateral error away.

The run gives the law each step's record (estimate, measurement, error, Jacobian, limits;
docs/USER_GUIDE.md, "Controllers in Python") and applies the moves it returns with
NeedleLab's plant, sensor, bounds and stop tests. Run through the worst-case 5 mm template grid, where the straight insertion
misses by about 2.5 mm:

    PYTHONPATH=build/release/python python3 examples/python/my_controller.py --target 9
"""

import argparse
import os

import numpy as np

import needlelab


class Proportional:
    """Insertion proportional to the depth error; base and template move, with the least
    effort, so that the tip's lateral error shrinks by `gain` per step."""

    def __init__(self, gain=0.5):
        self.gain = gain

    def reset(self, run):
        pass  # no memory to clear

    def step(self, record):
        e = record["error"]          # y - y_desired: [x_tip mm, y_tip mm, slope]
        j = record["jacobian"][1, 1:]  # d y_tip / d [y_base, y_template]
        lateral = -self.gain * e[1] * j / (j @ j) if j @ j > 1e-12 else np.zeros(2)
        return {"insert": -e[0], "base": lateral[0], "template": lateral[1]}  # the run clips to 1 mm


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    grid = os.path.join(here, "..", "..", "phantoms", "scenarios", "grid-worst.json")
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--phantom", default=grid if os.path.exists(grid) else needlelab.default_phantom())
    parser.add_argument("--target", type=int, default=9)
    parser.add_argument("--task", default="point", choices=["path", "point"])
    parser.add_argument("--gain", type=float, default=0.5)
    args = parser.parse_args()

    model = needlelab.Model(needlelab.load_phantom(args.phantom))
    for controller in (Proportional(args.gain), "none", "mech"):
        run = needlelab.ControlRun(model, args.target, args.task, controller)
        run.run_to_end()
        print(f"{run.controller:>12}: {run.stop_reason:<16} {len(run.history):>3} steps, "
              f"final error {run.history[-1]['err_mm']:.3f} mm, P base {run.effort['p_base']:.2f} %, "
              f"P template {run.effort['p_template']:.2f} %")


if __name__ == "__main__":
    main()
