#!/usr/bin/python3
"""Markdown report of a study: planner table, success rates with Fisher tests, success curves.

usage: /usr/bin/python3 reports/report.py --out REPORT.md --curve CURVE.csv --rcap-stats BIN
                                          --plans P1.h5 ... --outcomes O1.h5 ...
Plans and outcomes files pair up in order (one per method). Figures are written next to the report.
Fisher's exact tests come from `rcap-stats fisher` (one implementation, tested against R).
"""
import argparse
import csv
import math
import os
import subprocess
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plan_summary  # noqa: E402


def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def label(path):
    with h5py.File(path, "r") as f:
        return f"{text(f.attrs['method'])}_N{int(f.attrs['particles'])}"


def outcome_counts(path):
    with h5py.File(path, "r") as f:
        s = f["outcomes"]["success"][:]
        plans = len(np.unique(f["outcomes"]["plan"][:])) if len(s) else 0
        return int(s.sum()), int(len(s)), plans, text(f.attrs["vary"]), int(f.attrs["executions_per_plan"])


def fisher_less(rcap_stats, a, b):
    """One-sided p (A worse than B) and two-sided p from rcap-stats fisher."""
    out = subprocess.run([rcap_stats, "fisher", f"{a[0]}/{a[1]}", f"{b[0]}/{b[1]}"], check=True,
                         capture_output=True, text=True).stdout
    p = {}
    for line in out.splitlines():
        for key, tag in (("two", "two-sided"), ("less", "one-sided less")):
            if line.strip().startswith(tag):
                p[key] = line.split("p = ")[1].split()[0]
    return p["less"], p["two"]


def read_curves(path):
    curves = {}
    with open(path) as f:
        rows = [r for r in f if not r.startswith("#")]
    for r in csv.DictReader(rows):
        c = curves.setdefault(r["label"], {k: [] for k in ("left", "right", "rate", "lo", "hi", "count")})
        c["left"].append(float(r["left"]))
        c["right"].append(float(r["right"]))
        c["rate"].append(float(r["rate"]))
        c["lo"].append(float(r["bootstrap_lower"]))
        c["hi"].append(float(r["bootstrap_upper"]))
        c["count"].append(int(r["count"]))
    return curves


def plot_curves(curves, path, parameter):
    fig, ax = plt.subplots(figsize=(7, 4))
    for name, c in curves.items():
        x = np.sqrt(np.array(c["left"]) * np.array(c["right"]))
        rate = np.array(c["rate"])
        if np.all(np.isnan(rate)):
            continue
        ax.plot(x, rate, marker=".", label=name)
        ax.fill_between(x, np.array(c["lo"]), np.array(c["hi"]), alpha=0.2)
    ax.set_xscale("log", base=2)
    ax.set_ylim(-0.02, 1.02)
    ax.set_xlabel(f"{parameter} during execution (log2 axis)")
    ax.set_ylabel("success rate")
    ax.set_title("Success rate over the varied parameter (bands: bootstrap over plans, 95 %)")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", required=True)
    ap.add_argument("--curve", required=True)
    ap.add_argument("--rcap-stats", required=True)
    ap.add_argument("--plans", nargs="+", required=True)
    ap.add_argument("--outcomes", nargs="+", required=True)
    ap.add_argument("--parameter", default="friction")
    args = ap.parse_args()
    if len(args.plans) != len(args.outcomes):
        raise SystemExit("report.py: --plans and --outcomes must pair up")

    out_dir = os.path.dirname(os.path.abspath(args.out))
    figure = os.path.splitext(args.out)[0] + f"_success_{args.parameter}.png"
    curves = read_curves(args.curve)
    plot_curves(curves, figure, args.parameter)

    with h5py.File(args.plans[0], "r") as f:
        scenario, version = text(f.attrs["scenario"]), text(f.attrs["rcap_version"])
        mujoco = text(f.attrs["mujoco_version"])
    lines = [f"# rcap study: {scenario}", "",
             f"rcap {version}, MuJoCo {mujoco}. Made by `reports/report.py` from the files listed below.", "",
             "## Planning", ""]
    lines += [plan_summary.HEADER, plan_summary.RULE] + [plan_summary.row(p) for p in args.plans]
    counts = {}
    lines += ["", "## Execution under model error", ""]
    lines += ["| method | plans replayed | executions | successes | success rate | Wilson 95 % | varied |",
              "|---|---|---|---|---|---|---|"]
    for p, o in zip(args.plans, args.outcomes):
        k, n, plans, vary, per = outcome_counts(o)
        counts[label(p)] = (k, n)
        if n == 0:
            lines.append(f"| {label(p)} | 0 | 0 | - | no solved plans | - | {vary} + grasp offset |")
            continue
        z = 1.959963984540054
        c = (k + z * z / 2) / (n + z * z)
        h = z * math.sqrt(k * (n - k) / n + z * z / 4) / (n + z * z)
        lines.append(f"| {label(p)} | {plans} | {n} ({per} per plan) | {k} | {100.0 * k / n:.1f} % "
                     f"| [{100 * (c - h):.1f}, {100 * (c + h):.1f}] % | {vary} + grasp offset |")
    names = [m for m in counts if counts[m][1] > 0]
    if len(names) >= 2:
        lines += ["", "Fisher's exact test on the pooled executions: one-sided (A worse than B) and two-sided, "
                  "from `rcap-stats fisher`. Executions of one plan are correlated, so read these p values "
                  "as a screen; the bootstrap bands below account for the clustering.", "",
                  "| A | B | p (A worse) | p two-sided |", "|---|---|---|---|"]
        for i, a in enumerate(names):
            for b in names[i + 1:]:
                less, two = fisher_less(args.rcap_stats, counts[a], counts[b])
                lines.append(f"| {a} | {b} | {less} | {two} |")
    lines += ["", f"## Success rate over {args.parameter}", "",
              f"![success over {args.parameter}]({os.path.relpath(figure, out_dir)})", "",
              f"Data: `{os.path.relpath(args.curve, out_dir)}` (log2 bins; Wilson and bootstrap bands).", "",
              "## Inputs", ""]
    lines += [f"- `{p}`, `{o}`" for p, o in zip(args.plans, args.outcomes)]
    tmp = args.out + ".tmp"
    with open(tmp, "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(tmp, args.out)
    print(f"wrote {args.out} and {figure}")


if __name__ == "__main__":
    main()
