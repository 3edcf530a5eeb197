#!/usr/bin/python3
"""Planner benchmark table from rcap plans files (docs/PERFORMANCE.md).

usage: /usr/bin/python3 reports/plan_summary.py PLANS.h5 [PLANS.h5 ...]

One Markdown row per file: scenario, method, N, trajectories, solved rate, median / max wall time of the
solved ones, median iterations and nodes, simulated particle-steps per second, rejections, the solved
plans' median duration (after shortening; the search's in parentheses when shortened), median
particles added by augmentation, and the median robustness estimate (held-out executions).
"""
import sys

import h5py
import numpy as np


def text(attr):
    return attr.decode() if isinstance(attr, bytes) else str(attr)


def row(path):
    with h5py.File(path, "r") as f:
        if text(f.attrs.get("format", b"")) != "rcap-plans":
            raise SystemExit(f"{path}: not an rcap plans file")
        s = {k: f["summary"][k][:] for k in f["summary"]}
        solved = s["solved"].astype(bool)
        k = len(solved)
        t = s["wall_time_s"]
        rate = s["simulated_steps"].sum() / max(t.sum(), 1e-9)
        med = f"{np.median(t[solved]):.1f}" if solved.any() else "-"
        mx = f"{t[solved].max():.1f}" if solved.any() else "-"
        rejected = sum(int(s[c].sum()) for c in s if c.startswith("rejected_"))
        budget = " + ".join(b for b in (f"{float(f.attrs['time_budget_s']):g} s" if f.attrs["time_budget_s"] > 0 else "",
                                         f"{int(f.attrs['max_iterations'])} it" if f.attrs["max_iterations"] > 0 else "")
                            if b)
        duration = "-"
        if solved.any():
            duration = f"{np.median(s['duration_s'][solved]):.1f}"
            searched = s.get("searched_duration_s")
            if searched is not None and np.any(searched[solved] != s["duration_s"][solved]):
                duration += f" ({np.median(searched[solved]):.1f})"
        added = f"{np.median(s['particles_added'][solved]):.0f}" if solved.any() and "particles_added" in s else "-"
        estimate = "-"
        if solved.any() and "estimate_trials" in s and np.any(s["estimate_trials"][solved] > 0):
            est = s["estimate_rate"][solved]
            estimate = f"{100 * np.nanmedian(est):.1f} %"
        return (f"| {text(f.attrs['scenario'])} | {text(f.attrs['method'])} | {int(f.attrs['particles'])} | {k} "
                f"| {solved.sum()}/{k} ({100.0 * solved.mean():.0f} %) | {med} | {mx} "
                f"| {np.median(s['iterations']):.0f} | {np.median(s['nodes']):.0f} | {rate:,.0f} | {rejected} "
                f"| {budget} | {duration} | {added} | {estimate} |")


HEADER = ("| scenario | method | N | K | solved | median s (solved) | max s (solved) | median iterations "
          "| median nodes | particle-steps/s | rejected | budget | median plan s (searched) | median added "
          "| median robustness estimate |")
RULE = "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"


def main(paths):
    if not paths:
        raise SystemExit(__doc__)
    print(HEADER)
    print(RULE)
    for p in paths:
        print(row(p))


if __name__ == "__main__":
    main(sys.argv[1:])
