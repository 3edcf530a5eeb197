#!/usr/bin/python3
"""Where each planning run spent its iterations, from the progress history in rcap plans files.

usage: /usr/bin/python3 reports/plan_progress.py PLANS.h5 [PLANS.h5 ...]

The planner records the most advanced node each time it changes, with its progress keys (the file
names them: plans format 4 stores a key matrix and its names, older files one column per key). Per
trajectory this prints the first iteration at which all N particles were past the entry plane (key
entered_count), all N were near the goal (near_count: dist(q) below the scenario's progress
distance), and the goal fraction first reached 0.5 and 0.9, then the medians of the two phases:
before all particles were near, and from there to the goal. A key the run did not rank by shows "–".
"""
import sys

import h5py
import numpy as np


def text(attr):
    return attr.decode() if isinstance(attr, bytes) else str(attr)


def progress_keys(path, name, p):
    """The progress keys of a trajectory's progress group, by name: {name: values per record}."""
    if "keys" in p:  # format 4: the r x K matrix, its names and senses attributes of the group
        names = [k for k in text(p.attrs["key_names"]).split(",") if k]
        keys = p["keys"][:]
        if keys.ndim != 2 or keys.shape[1] != len(names):
            raise SystemExit(f"{path}: {name}/progress: dataset 'keys' has shape {keys.shape} for {len(names)} key names")
        return {k: keys[:, j] for j, k in enumerate(names)}
    # before format 4: one column per key
    return {k: p[k][:] for k in ("entered_count", "near_count", "goal_fraction", "mean_goal_distance_m") if k in p}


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
            keys = progress_keys(path, name, p)

            def reached(key, bar):
                return first(it, keys[key] >= bar) if key in keys else None

            status = text(g.attrs["status"])
            solved = status == "exact"
            total = int(g.attrs["iterations"])
            all_near = reached("near_count", n)
            print(f"| {int(g.attrs['index'])} | {status} | {total} | {cell(reached('entered_count', n))} "
                  f"| {cell(all_near)} | {cell(reached('goal_fraction', 0.5))} | {cell(reached('goal_fraction', 0.9))} "
                  f"| {total if solved else '–'} |")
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
