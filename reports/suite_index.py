#!/usr/bin/python3
"""Index report over several studies (pipelines/suite.mk): one table of every (benchmark, method)
with its planning and replay figures, and links to each study's report.

usage: /usr/bin/python3 reports/suite_index.py --out INDEX.md --rcap-stats BIN STUDY_DIR [STUDY_DIR ...]
Each STUDY_DIR holds a study.mk output: plans_M.h5, outcomes_M.h5, report.md.
"""
import argparse
import glob
import os

import h5py
import numpy as np

import rcap_files
from rcap_files import text


def row(rcap_stats, plans, outcomes):
    with h5py.File(plans, "r") as f:
        scenario, method, n = text(f.attrs["scenario"]), text(f.attrs["method"]), int(f.attrs["particles"])
        s = {k: f["summary"][k][:] for k in ("solved", "wall_time_s", "nodes")}
    solved = s["solved"].astype(bool)
    med = f"{np.median(s['wall_time_s'][solved]):.1f}" if solved.any() else "-"
    nodes = f"{np.median(s['nodes']):.0f}" if len(solved) else "-"
    with h5py.File(outcomes, "r") as f:
        ok = f["outcomes"]["success"][:]
        vary = text(f.attrs["vary"])
    if len(ok):
        lo, hi = rcap_files.wilson(rcap_stats, int(ok.sum()), len(ok))
        replay = f"{100.0 * ok.mean():.1f} % [{100 * lo:.1f}, {100 * hi:.1f}] % of {len(ok)}"
    else:
        replay = "no solved plans"
    return (f"| {scenario} | {method} | {n} | {solved.sum()}/{len(solved)} | {med} | {nodes} | {replay} "
            f"| {vary} + offset |")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", required=True)
    ap.add_argument("--rcap-stats", required=True, help="the rcap-stats binary (Wilson intervals)")
    ap.add_argument("studies", nargs="+")
    args = ap.parse_args()
    out_dir = os.path.dirname(os.path.abspath(args.out))
    lines = ["# rcap benchmark suite", "",
             "Every (benchmark, method) of the suite: plans solved, median planning time of the solved ones, "
             "median tree nodes, and the replay success rate with its Wilson 95 % interval. Details, curves "
             "and figures are in each benchmark's report.", "",
             "| benchmark | method | N | solved | median planning s | median nodes | replay success | varied |",
             "|---|---|---|---|---|---|---|---|"]
    for study in args.studies:
        for method in ("est", "best", "mbest"):
            plans = os.path.join(study, f"plans_{method}.h5")
            if os.path.exists(plans):
                lines.append(row(args.rcap_stats, plans, os.path.join(study, f"outcomes_{method}.h5")))
    lines += ["", "## Reports", ""]
    for study in args.studies:
        report = os.path.join(study, "report.md")
        if not os.path.exists(report):
            raise SystemExit(f"suite_index.py: {report} is missing")
        figures = sorted(glob.glob(os.path.join(study, "report_*.png")))
        lines.append(f"- [{os.path.basename(os.path.normpath(study))}]({os.path.relpath(report, out_dir)}) "
                     f"({len(figures)} figures)")
    tmp = args.out + ".tmp"
    with open(tmp, "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(tmp, args.out)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
