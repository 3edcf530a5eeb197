#!/usr/bin/env python3
"""The study report's numbers equal those computed here, directly from the outcomes files.

  check_report_numbers.py OUT [--methods est_N1 best_N3 mbest_N3] [--ablation 1 3]

For every method: its plans were all solved and replayed (plans replayed = the plans file's trajectory
count, executions > 0), and the "Execution under model error" row has the file's plans, executions,
successes, success rate and Wilson 95 % interval; the one-sided Fisher p of every pair equals the
hypergeometric tail summed here; the ablation table's executions and rates (N = 1 from ablation/,
N = 3 from the study's MB-EST file); the named-conditions table's k/n per condition and method and
its **all** row. The Wilson interval is found here by bisection on the score inequality, not with the
report's closed form, and the Fisher tail from binomial coefficients, not from rcap-stats.
Exit 0 when everything matches, 1 (listing every mismatch) otherwise.
"""
import argparse
import glob
import math
import os
import re
import sys

import h5py
import numpy as np

Z = 1.959963984540054
errors = []


def check(ok, what):
    if not ok:
        errors.append(what)


def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def label(path):
    with h5py.File(path, "r") as f:
        return f"{text(f.attrs['method'])}_N{int(f.attrs['particles'])}"


def counts(path):
    with h5py.File(path, "r") as f:
        s = f["outcomes"]["success"][:].astype(bool)
        return {"k": int(s.sum()), "n": int(len(s)), "plans": len(set(f["outcomes"]["plan"][:].tolist())),
                "per": int(f.attrs["executions_per_plan"]), "condition": f["outcomes"]["condition"][:],
                "success": s, "conditions": text(f.attrs["conditions"])}


def wilson_bisect(k, n):
    """The score interval's ends: the p where |k/n - p| = Z sqrt(p (1 - p) / n), by bisection."""
    phat = k / n
    g = lambda p: (phat - p) ** 2 - Z * Z * p * (1 - p) / n  # noqa: E731  (<= 0 inside the interval)
    def root(lo, hi):  # g(lo) and g(hi) of opposite signs
        for _ in range(200):
            mid = (lo + hi) / 2
            if (g(mid) <= 0) == (g(lo) <= 0):
                lo = mid
            else:
                hi = mid
        return (lo + hi) / 2
    lower = 0.0 if k == 0 else root(0.0, phat)
    upper = 1.0 if k == n else root(phat, 1.0)
    return lower, upper


def fisher_less(ka, na, kb, nb):
    """P(X <= ka) for X hypergeometric: ka + kb successes among na + nb, na of them drawn for A."""
    K, N = ka + kb, na + nb
    total = math.comb(N, na)
    return sum(math.comb(K, x) * math.comb(N - K, na - x) for x in range(max(0, na - (N - K)), ka + 1)) / total


def table_rows(md, heading):
    """Rows (lists of cells) of the first table after `heading`."""
    start = md.index(heading)
    rows, seen = [], False
    for line in md[start:].splitlines():
        if line.startswith("|"):
            seen = True
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            if not set(cells[0]) <= set("-"):
                rows.append(cells)
        elif seen:
            break
    return rows[1:]  # without the header


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--methods", nargs="+", default=["est_N1", "best_N3", "mbest_N3"])
    args = ap.parse_args()
    md = open(os.path.join(args.out, "report.md")).read()
    files = {label(p): p for p in glob.glob(os.path.join(args.out, "outcomes_*.h5"))}
    check(sorted(files) == sorted(args.methods), f"outcomes files {sorted(files)}, expected {sorted(args.methods)}")
    data = {m: counts(p) for m, p in files.items()}

    rows = {r[0]: r for r in table_rows(md, "## Execution under model error")}
    for m, c in data.items():
        plans_file = files[m].replace("outcomes_", "plans_")
        with h5py.File(plans_file, "r") as f:
            trajectories = int(f.attrs["trajectories"])
            solved = int(f["summary"]["solved"][:].sum())
        check(solved == trajectories, f"{m}: {solved} of {trajectories} plans solved")
        check(c["plans"] == trajectories and c["n"] > 0, f"{m}: {c['plans']} plans replayed, {c['n']} executions")
        lo, hi = wilson_bisect(c["k"], c["n"])
        want = [m, str(c["plans"]), f"{c['n']} ({c['per']} per plan)", str(c["k"]), f"{100.0 * c['k'] / c['n']:.1f} %",
                f"[{100 * lo:.1f}, {100 * hi:.1f}] %"]
        check(rows.get(m, [])[:6] == want, f"{m}: report row {rows.get(m)}, from the outcomes file {want}")

    # One-sided Fisher (A worse than B) for every pair in the report's table.
    fisher = table_rows(md, "| A | B | p (A worse) | p two-sided |")
    check(len(fisher) == len(data) * (len(data) - 1) // 2, f"{len(fisher)} Fisher rows for {len(data)} methods")
    for a, b, p_less, _ in fisher:
        want = fisher_less(data[a]["k"], data[a]["n"], data[b]["k"], data[b]["n"])
        check(math.isclose(float(p_less), want, rel_tol=1e-5, abs_tol=1e-300),
              f"Fisher {a} vs {b}: report {p_less}, from the outcomes files {want:.6g}")

    # Success within a cycle time, recomputed from the files: a success's cycle ends at its first time
    # in the goal plus the settle hold (first_goal_time_s, settle_time_s), or after its whole plan.
    cycles = {r[0]: r for r in table_rows(md, "## Success within a cycle time")}
    check(sorted(cycles) == sorted(data), f"cycle rows {sorted(cycles)}, expected {sorted(data)}")
    for m, p in files.items():
        with h5py.File(p, "r") as f:
            o = f["outcomes"]
            ok, first, plan = o["success"][:].astype(bool), o["first_goal_time_s"][:], o["plan"][:]
            hold, ends = float(f.attrs["settle_time_s"]), int(f.attrs["execution_ends_at_insertion"]) == 1
        if ends:
            end = first + hold
        else:
            with h5py.File(p.replace("outcomes_", "plans_"), "r") as f:
                by_plan = {int(t): d for t, d in zip(f["summary"]["trajectory"][:], f["summary"]["duration_s"][:])}
            end = np.array([by_plan[int(k)] + hold for k in plan])
        want = [m] + [f"{100.0 * np.sum(ok & (end <= t)) / len(ok):.1f} %" for t in (10, 30, 60, 120)]
        want += [f"{100.0 * ok.sum() / len(ok):.1f} %", f"{np.median(end[ok]):.1f} s" if ok.any() else "-"]
        check(cycles.get(m, [])[:7] == want, f"{m}: cycle row {cycles.get(m)}, from the outcomes file {want}")
        check(ends == (cycles.get(m, [""])[-1] == "at the confirmed insertion"), f"{m}: cycle row's end {cycles.get(m)}")

    # The particle-count ablation: N = 1 from ablation/, N = 3 is the study's MB-EST file.
    ablation = {r[0]: r for r in table_rows(md, "## Particle-count ablation")}
    sources = {"1": glob.glob(os.path.join(args.out, "ablation", "outcomes_mbest_N1.h5")),
               "3": [files.get("mbest_N3")] if "mbest_N3" in files else []}
    for n_particles, paths in sources.items():
        if not paths:
            check(False, f"no outcomes file for the ablation's N = {n_particles}")
            continue
        c = counts(paths[0])
        check(c["n"] > 0, f"ablation N = {n_particles}: no executions")
        lo, hi = wilson_bisect(c["k"], c["n"]) if c["n"] else (0, 0)
        want = [n_particles, str(c["n"]), f"{100.0 * c['k'] / c['n']:.1f} %" if c["n"] else "-",
                f"[{100 * lo:.1f}, {100 * hi:.1f}] %"]
        check(ablation.get(n_particles) == want, f"ablation N = {n_particles}: report {ablation.get(n_particles)}, expected {want}")

    # Named conditions: k/n per condition and method, and the **all** row.
    conditions = table_rows(md, "| condition | friction |")
    cond_files = {label(p): counts(p) for p in glob.glob(os.path.join(args.out, "conditions_*.h5"))}
    if cond_files:
        names = [line.split(",")[0] for line in next(iter(cond_files.values()))["conditions"].splitlines()[1:] if line]
        check(len(conditions) == len(names) + 1, f"{len(conditions)} condition rows for {len(names)} conditions + all")
        for i, row in enumerate(conditions):
            is_all = row[0] == "**all**"
            check(is_all or row[0] == names[i], f"condition row {i}: {row[0]}, expected {names[i] if i < len(names) else '**all**'}")
            for j, m in enumerate(args.methods):
                c = cond_files[m]
                mask = np.ones(c["n"], bool) if is_all else c["condition"] == i
                k, n = int(c["success"][mask].sum()), int(mask.sum())
                want = f"{k}/{n} ({100.0 * k / n:.1f} %)"
                check(row[2 + j] == want, f"condition {row[0]}, {m}: report {row[2 + j]}, from the file {want}")

    for e in errors:
        print("MISMATCH:", e)
    if not errors:
        print(f"report numbers equal the outcomes files: {len(data)} methods, {len(fisher)} Fisher pairs, "
              f"ablation, {len(conditions)} condition rows")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
