#!/usr/bin/python3
"""Where each planning run spent its iterations, from the progress history in rcap plans files.

usage: /usr/bin/python3 reports/plan_progress.py PLANS.h5 [PLANS.h5 ...]

The planner records the most advanced node each time it changes (particles past the entry plane,
particles near the goal, goal fraction, mean dist(q)). Per trajectory this prints the first iteration
at which all N particles were past the entry plane, all N were near the goal (dist(q) below the
scenario's progress distance), and the goal fraction first reached each tenth, then the medians of
the two phases: before all particles were near, and from there to the goal.
"""
import sys

import h5py
import numpy as np


def text(attr):
    return attr.decode() if isinstance(attr, bytes) else str(attr)


def first(it, mask):
    hit = np.flatnonzero(mask)
    return int(it[hit[0]]) if hit.size else None


def cell(v):
    return "–" if v is None else str(v)


def report(path):
    with h5py.File(path, "r") as f:
        if f.attrs.get("format", b"") not in (b"rcap-plans", "rcap-plans"):
            raise SystemExit(f"{path}: not an rcap plans file")
        n = int(f.attrs["particles"])
        print(f"{path}: {text(f.attrs['scenario'])} {text(f.attrs['method'])} N = {n}")
        print()
        print("| trajectory | status | iterations | all entered | all near | goal fraction 0.5 | goal fraction 0.9 | "
              "solved at |")
        print("|---|---|---|---|---|---|---|---|")
        searching, finishing = [], []
        for name in sorted(f["trajectories"], key=lambda s: int(f["trajectories"][s].attrs["index"])):
            g = f["trajectories"][name]
            if "progress" not in g:
                raise SystemExit(f"{path}: {name} has no progress history (written before rcap recorded it)")
            p = g["progress"]
            it = p["iteration"][:]
            entered, near, frac = p["entered_count"][:], p["near_count"][:], p["goal_fraction"][:]
            status = text(g.attrs["status"])
            solved = status == "exact"
            total = int(g.attrs["iterations"])
            all_near = first(it, near >= n)
            print(f"| {int(g.attrs['index'])} | {status} | {total} | {cell(first(it, entered >= n))} | {cell(all_near)} "
                  f"| {cell(first(it, frac >= 0.5))} | {cell(first(it, frac >= 0.9))} | {total if solved else '–'} |")
            if all_near is not None and solved:
                searching.append(all_near)
                finishing.append(total - all_near)
        if searching:
            print()
            print(f"Solved runs whose particles all came near ({len(searching)}): median {np.median(searching):.0f} "
                  f"iterations until all were near, then {np.median(finishing):.0f} to the goal.")
        print()


def main(paths):
    if not paths:
        raise SystemExit(__doc__)
    for p in paths:
        report(p)


if __name__ == "__main__":
    main(sys.argv[1:])
