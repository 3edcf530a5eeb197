#!/usr/bin/python3
"""Markdown report of a study: planner figures and table, success rates with Fisher tests, success
curves, and (when given) the particle-count ablation, the named-conditions table and heat maps.

usage: /usr/bin/python3 reports/report.py --out REPORT.md --curve CURVE.csv --rcap-stats BIN
           --plans P1.h5 ... --outcomes O1.h5 ... [--ablation ABLATION.csv --ablation-plans A1.h5 ...]
           [--table TABLE.md] [--heatmap GRID.csv] [--rcap-render BIN]
Plans and outcomes files pair up in order (one per method). Figures are written next to the report
(REPORT_*.png). Fisher's exact tests come from `rcap-stats fisher` (one implementation, tested
against R); the CSV inputs come from `rcap-stats curve`, `table` and `heatmap`. With --rcap-render, the
report shows executions (filmstrips of a success and a failure at low and high friction per method,
re-created from the outcomes rows, with videos) and the Fig. 4 view (part-tip traces along each
method's plan); without it, or when the binary is missing, it says rendering is unavailable.
"""
import argparse
import csv
import math
import os
import subprocess
import sys
import time

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plan_summary  # noqa: E402
import rcap_files  # noqa: E402
from rcap_files import csv_rows, label, outcome_counts, text  # noqa: E402,F401


def read_curves(path):
    curves = {}
    for r in csv_rows(path):
        c = curves.setdefault(r["label"], {k: [] for k in ("left", "right", "rate", "lo", "hi", "count")})
        c["left"].append(float(r["left"]))
        c["right"].append(float(r["right"]))
        c["rate"].append(float(r["rate"]))
        c["lo"].append(float(r["bootstrap_lower"]))
        c["hi"].append(float(r["bootstrap_upper"]))
        c["count"].append(int(r["count"]))
    return curves


def plot_curves(curves, path, parameter, title):
    fig, ax = plt.subplots(figsize=(7, 4))
    drawn = 0
    for name, c in curves.items():
        x = np.sqrt(np.array(c["left"]) * np.array(c["right"]))
        rate = np.array(c["rate"])
        if np.all(np.isnan(rate)):
            continue
        ax.plot(x, rate, marker=".", label=name)
        ax.fill_between(x, np.array(c["lo"]), np.array(c["hi"]), alpha=0.2)
        drawn += 1
    ax.set_xscale("log", base=2)
    ax.set_ylim(-0.02, 1.02)
    ax.set_xlabel(f"{parameter} during execution (log2 axis)")
    ax.set_ylabel("success rate")
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    if drawn:
        ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plan_metrics(path):
    with h5py.File(path, "r") as f:
        s = {k: f["summary"][k][:] for k in f["summary"]}
    return s["solved"].astype(bool), s["wall_time_s"], s["nodes"]


def plot_planning(plans, path):
    """Solved rate, planning time and tree size per method (the planners' benchmark figures)."""
    names = [label(p) for p in plans]
    metrics = [plan_metrics(p) for p in plans]
    fig, axes = plt.subplots(1, 3, figsize=(11, 3.6))
    x = np.arange(len(names))
    axes[0].bar(x, [100.0 * m[0].mean() if len(m[0]) else 0 for m in metrics], color="tab:blue")
    axes[0].set_ylabel("solved trajectories (%)")
    axes[0].set_ylim(0, 105)
    for ax, idx, ylabel in ((axes[1], 1, "planning wall time (s)"), (axes[2], 2, "tree nodes")):
        for i, m in enumerate(metrics):
            jitter = (np.arange(len(m[idx])) % 7 - 3) * 0.04
            ax.scatter(i + jitter[m[0]], m[idx][m[0]], marker="o", color="tab:green", s=18,
                       label="solved" if i == 0 else None)
            ax.scatter(i + jitter[~m[0]], m[idx][~m[0]], marker="x", color="tab:red", s=18,
                       label="unsolved (budget)" if i == 0 else None)
        ax.set_ylabel(ylabel)
    axes[1].legend(fontsize=8)
    for ax in axes:
        ax.set_xticks(x)
        ax.set_xticklabels(names, rotation=20)
        ax.grid(True, axis="y", alpha=0.3)
    fig.suptitle("Planning per method (one marker per trajectory)")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


UNITS = {"stiffness": "N m/rad", "damping": "N m s/rad", "friction": "1"}


def plan_estimates(plans_path):
    """trajectory -> (estimate successes, trials) of the solved plans with an estimate."""
    out = {}
    with h5py.File(plans_path, "r") as f:
        for name in f["trajectories"]:
            g = f["trajectories"][name]
            if text(g.attrs["status"]) == "exact" and int(g.attrs.get("estimate_trials", 0)) > 0:
                out[int(g.attrs["index"])] = (int(g.attrs["estimate_successes"]), int(g.attrs["estimate_trials"]))
    return out


def measured_per_plan(outcomes_path):
    """trajectory -> (successes, executions) in an outcomes file."""
    with h5py.File(outcomes_path, "r") as f:
        plan, success = f["outcomes"]["plan"][:], f["outcomes"]["success"][:]
    return {int(p): (int(success[plan == p].sum()), int((plan == p).sum())) for p in np.unique(plan)}


def plot_calibration(rows, path):
    """Predicted (the plan's robustness estimate) against measured success, one marker per plan."""
    fig, ax = plt.subplots(figsize=(4.8, 4.6))
    for name, points in rows.items():
        if not points:
            continue
        pred = np.array([p[0] for p in points])
        meas = np.array([p[1] for p in points])
        perr = np.array([[p[0] - p[2], p[3] - p[0]] for p in points]).T
        merr = np.array([[p[1] - p[4], p[5] - p[1]] for p in points]).T
        ax.errorbar(pred, meas, xerr=perr, yerr=merr, fmt="o", ms=4, capsize=2, label=name, alpha=0.8)
    ax.plot([0, 1], [0, 1], color="grey", lw=1, ls="--")
    ax.set_xlim(-0.02, 1.02)
    ax.set_ylim(-0.02, 1.02)
    ax.set_xlabel("predicted: held-out estimate at planning time")
    ax.set_ylabel("measured: success over the replays")
    ax.set_title("Robustness estimate vs replays (Wilson 95 %)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def octave_table(outcomes_paths, labels, parameter):
    """Markdown rows: success per log2 octave of `parameter` for each outcomes file, and the minimum."""
    edges = None
    rows = []
    for path, name in zip(outcomes_paths, labels):
        with h5py.File(path, "r") as f:
            key_lo, key_hi = f"eval_min_{parameter}", f"eval_max_{parameter}"
            if key_lo not in f.attrs or len(f["outcomes"]["success"]) == 0:
                continue
            lo, hi = float(f.attrs[key_lo]), float(f.attrs[key_hi])
            column = {"stiffness": "stiffness_Nm_per_rad", "damping": "damping_Nms_per_rad"}.get(parameter, parameter)
            x, success = f["outcomes"][column][:], f["outcomes"]["success"][:].astype(bool)
        octaves = max(1, int(round(math.log2(hi / lo))))
        edges = [lo * 2 ** (k * math.log2(hi / lo) / octaves) for k in range(octaves + 1)]
        rates = []
        for k in range(octaves):
            inside = (x >= edges[k]) & ((x < edges[k + 1]) if k + 1 < octaves else (x <= edges[k + 1] * (1 + 1e-12)))
            rates.append(100.0 * success[inside].mean() if inside.any() else float("nan"))
        rows.append(f"| {name} | " + " | ".join("-" if math.isnan(r) else f"{r:.1f} %" for r in rates) +
                    f" | {np.nanmin(rates):.1f} % |")
    if edges is None:
        return []
    head = "| method | " + " | ".join(f"{a:.3g}–{b:.3g}" for a, b in zip(edges[:-1], edges[1:])) + " | lowest octave |"
    return [head, "|" + "---|" * (len(edges) + 1)] + rows


CYCLE_LIMITS_S = (10, 30, 60, 120)


def success_cycles(outcomes_path, plans_path):
    """Per execution, the cycle in s a success took (inf for a failure), and whether executions end at the
    confirmed insertion. A goal-held execution that ends there (goal.end_when_held) ends at its first
    time in the goal plus the settle hold; any other runs its plan's whole duration and the hold."""
    with h5py.File(outcomes_path, "r") as f:
        o = f["outcomes"]
        success, plan, first = o["success"][:].astype(bool), o["plan"][:], o["first_goal_time_s"][:]
        settle_s = float(f.attrs["settle_time_s"])
        at_insertion = bool(int(f.attrs["execution_ends_at_insertion"]))
    if at_insertion:
        cycle = first + settle_s
    else:
        with h5py.File(plans_path, "r") as f:
            duration = dict(zip(f["summary"]["trajectory"][:].tolist(), f["summary"]["duration_s"][:].tolist()))
        cycle = np.array([duration[int(k)] for k in plan], dtype=float) + settle_s
    return np.where(success, cycle, np.inf), at_insertion


def cycle_table(pairs):
    """Markdown rows: per method, the share of all executions that succeeded within each of
    CYCLE_LIMITS_S, in all, and a success's median cycle; and the curves for plot_cycles."""
    head = ("| method | " + " | ".join(f"within {t} s" for t in CYCLE_LIMITS_S) +
            " | in all | a success's cycle (median) | executions end |")
    rows, curves = [head, "|" + "---|" * (len(CYCLE_LIMITS_S) + 4)], {}
    for plans_path, outcomes_path in pairs:
        cycle, at_insertion = success_cycles(outcomes_path, plans_path)
        if len(cycle) == 0:
            continue
        done = cycle[np.isfinite(cycle)]
        median = f"{np.median(done):.1f} s" if len(done) else "-"
        rows.append(f"| {label(plans_path)} | " + " | ".join(f"{100.0 * np.count_nonzero(cycle <= t) / len(cycle):.1f} %" for t in CYCLE_LIMITS_S) +
                    f" | {100.0 * len(done) / len(cycle):.1f} % | {median} | "
                    f"{'at the confirmed insertion' if at_insertion else 'after the whole plan'} |")
        curves[label(plans_path)] = (np.sort(done), len(cycle))
    return rows, curves


def plot_cycles(curves, path):
    """Share of all executions that succeeded within a cycle time t, per method."""
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    end = max((done[-1] for done, _ in curves.values() if len(done)), default=1.0)
    for name, (done, n) in curves.items():
        # Flat after a method's last success, to the last success of any method.
        ax.step(np.concatenate([[0.0], done, [end]]), 100.0 * np.concatenate([np.arange(len(done) + 1), [len(done)]]) / n,
                where="post", label=name)
    ax.set_xlabel("cycle time t (s of simulated motion)")
    ax.set_ylabel("executions succeeded within t (%)")
    ax.set_ylim(0, 100)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title("Success within a cycle time")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_heatmaps(path, figure):
    rows = csv_rows(path)
    labels = list(dict.fromkeys(r["label"] for r in rows))
    xname, yname = rows[0]["x_param"], rows[0]["y_param"]
    fig, axes = plt.subplots(1, len(labels), figsize=(4.2 * len(labels) + 1, 3.8), squeeze=False,
                             constrained_layout=True)
    mesh = None
    for ax, name in zip(axes[0], labels):
        cells = [r for r in rows if r["label"] == name]
        xe = sorted({float(r["x_left"]) for r in cells} | {float(r["x_right"]) for r in cells})
        ye = sorted({float(r["y_left"]) for r in cells} | {float(r["y_right"]) for r in cells})
        grid = np.full((len(ye) - 1, len(xe) - 1), np.nan)
        for r in cells:
            if r["rate"] != "":
                grid[ye.index(float(r["y_left"])), xe.index(float(r["x_left"]))] = float(r["rate"])
        mesh = ax.pcolormesh(xe, ye, grid, vmin=0, vmax=1, cmap="viridis")
        ax.set_xscale("log", base=2)
        ax.set_yscale("log", base=2)
        ax.set_xlabel(f"{xname} ({UNITS.get(xname, '1')}, log2 axis)")
        ax.set_ylabel(f"{yname} ({UNITS.get(yname, '1')}, log2 axis)")
        ax.set_title(name)
    fig.colorbar(mesh, ax=axes[0].tolist(), label="success rate")
    fig.savefig(figure, dpi=120)
    plt.close(fig)
    return xname, yname


# --- executions (rcap-render) -------------------------------------------------------------------
FILM_FRAMES = 6
RENDER_FPS = 8  # frames per second of the videos (--render-fps; the smoke preset renders fewer)
RENDER_ARGS = ["--size", "240x180", "--camera", "part"]


def read_render_info(path):
    info = {}
    with open(path) as f:
        for line in f:
            key, _, value = line.rstrip("\n").partition(": ")
            info[key] = value
    return info


def pick_executions(outcomes_path):
    """(band, verdict, row) for a success and a failure in the lowest and the highest quarter of the
    drawn frictions, each the most extreme such row; missing combinations are left out."""
    with h5py.File(outcomes_path, "r") as f:
        mu = f["outcomes"]["friction"][:]
        ok = f["outcomes"]["success"][:].astype(bool)
    if len(mu) == 0:
        return []
    low, high = np.quantile(mu, 0.25), np.quantile(mu, 0.75)
    picks = []
    for band, mask, order in (("low", mu <= low, 1), ("high", mu >= high, -1)):
        for verdict, want in (("success", True), ("failure", False)):
            rows = np.nonzero(mask & (ok == want))[0]
            if len(rows):
                picks.append((band, verdict, int(rows[np.argmin(order * mu[rows])])))
    return picks


def render_executions(rcap_render, outcomes_path, name, exec_dir, fps=RENDER_FPS):
    """Renders the picked executions of one method; returns (band, verdict, row, dir, info) tuples."""
    done = []
    for band, verdict, row in pick_executions(outcomes_path):
        d = os.path.join(exec_dir, f"{name}_{band}_{verdict}")
        subprocess.run([rcap_render, "--outcomes", outcomes_path, "--execution", str(row), "--overwrite",
                        "--out", d, "--fps", str(fps)] + RENDER_ARGS, check=True, capture_output=True, text=True)
        done.append((band, verdict, row, d, read_render_info(os.path.join(d, "render.txt"))))
    return done


def plot_filmstrip(name, rendered, path):
    fig, axes = plt.subplots(len(rendered), FILM_FRAMES, figsize=(1.9 * FILM_FRAMES, 1.55 * len(rendered)),
                             squeeze=False)
    for r, (band, verdict, row, d, info) in enumerate(rendered):
        frames = int(info["frames"])
        picks = np.linspace(0, frames - 1, FILM_FRAMES).round().astype(int)
        fps = float(info["fps"])
        for c, k in enumerate(picks):
            ax = axes[r][c]
            ax.imshow(plt.imread(os.path.join(d, "frames", f"frame_{k:05d}.png")))
            ax.set_xticks([])
            ax.set_yticks([])
            t = min(k / fps, float(info["duration_s"]))
            title = f"t = {t:.1f} s"
            if c == FILM_FRAMES - 1:
                title = "success" if info["success"] == "1" else f"failed: {info['failure']}"
                ax.set_title(title, fontsize=8, color="tab:green" if info["success"] == "1" else "tab:red")
            else:
                ax.set_title(title, fontsize=7)
            if c == 0:
                ax.set_ylabel(f"{band} \u03bc = {float(info['friction']):.3g}\n#{row}", fontsize=7)
    fig.suptitle(f"{name}: executions re-created from the outcomes file", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def read_trace(path):
    series = {}
    for r in csv_rows(path):
        key = (int(r["plan"]), r["kind"], int(r["id"]))
        s = series.setdefault(key, {"friction": float(r["friction"]), "success": r["success"] == "1",
                                    "failure": r["failure"], "t": [], "x": [], "y": [], "z": []})
        s["t"].append(float(r["time_s"]))
        for axis in "xyz":
            s[axis].append(float(r[f"tip_{axis}_mm"]))
    return series


def plot_traces(traces, path, nominal, mu_range):
    """The paper's Fig. 4 view: tip depth and lateral position along each method's (first solved) plan."""
    fig, axes = plt.subplots(2, len(traces), figsize=(4.2 * len(traces) + 1.2, 5.6), squeeze=False, sharex="col",
                             constrained_layout=True)
    norm = matplotlib.colors.LogNorm(vmin=mu_range[0], vmax=mu_range[1])
    cmap = plt.get_cmap("viridis")
    for c, (name, series) in enumerate(traces):
        plans = sorted({k[0] for k in series})
        if not plans:
            continue
        plan = plans[0]
        for (p, kind, i), s in sorted(series.items()):
            if p != plan:
                continue
            lateral = np.hypot(s["x"], s["y"])
            if kind == "particle":
                style = dict(color=cmap(norm(s["friction"])), lw=0.9, alpha=0.8)
            else:
                style = dict(color="tab:blue" if s["friction"] < nominal else "tab:red", lw=2.0, ls="--",
                             label=f"replay \u03bc = {s['friction']:.3g}: "
                                   + ("success" if s["success"] else s["failure"]))
            axes[0][c].plot(s["t"], s["z"], **style)
            axes[1][c].plot(s["t"], lateral, **style)
        axes[0][c].axhline(0, color="k", lw=0.6)
        axes[0][c].axhline(20, color="0.5", lw=0.6, ls=":")
        axes[0][c].set_title(f"{name}, plan {plan}", fontsize=9)
        if c == 0:
            axes[0][c].set_ylabel("tip height above the goal, mm")
            axes[1][c].set_ylabel("tip off the hole axis, mm")
        axes[1][c].set_xlabel("time, s")
        axes[0][c].legend(fontsize=7, loc="upper right")
    sm = matplotlib.cm.ScalarMappable(norm=norm, cmap=cmap)
    fig.colorbar(sm, ax=axes, label="planning particle's friction", shrink=0.8)
    fig.suptitle("Part tip along each plan (dotted: the fixture's top; solid: the goal depth)", fontsize=9)
    fig.savefig(path, dpi=100)
    plt.close(fig)


def executions_section(args, out_dir, stem, rel, figures):
    lines = ["", "## Executions", ""]
    render = args.rcap_render
    if not render or not os.access(render, os.X_OK):
        why = f"`{render}` is not built" if render else "no rcap-render given"
        return lines + [f"Rendering unavailable ({why}: it needs OSMesa and libpng, see docs/RENDERING.md): "
                        "no filmstrips and no tip traces in this report."]
    start = time.monotonic()
    exec_dir = os.path.join(out_dir, "executions")
    os.makedirs(exec_dir, exist_ok=True)
    lines += ["For each method, a success and a failure from the lowest and the highest quarter of the drawn "
              "frictions (the most extreme such execution), re-created exactly from its outcomes row by "
              "`rcap-render --outcomes O --execution I` (the re-simulation is checked against the row). "
              "Camera on the part and the opening, fixture drawn transparent; the last frame gives the verdict.", ""]
    traces = []
    for p, o in zip(args.plans, args.outcomes):
        name = label(p)
        try:
            rendered = render_executions(render, o, name, exec_dir, args.render_fps)
        except subprocess.CalledProcessError as e:
            lines += [f"- {name}: rendering failed: {e.stderr.strip().splitlines()[-1] if e.stderr else e}"]
            continue
        if rendered:
            film = f"{stem}_executions_{name}.png"
            plot_filmstrip(name, rendered, film)
            figures.append(film)
            links = ", ".join(f"{band} \u03bc {float(info['friction']):.3g} {verdict}"
                              + (f" ({info['failure']})" if verdict == "failure" else "")
                              + f": [MP4]({rel(os.path.join(d, 'video.mp4'))}) [GIF]({rel(os.path.join(d, 'video.gif'))})"
                              for band, verdict, row, d, info in rendered)
            lines += [f"### {name}", "", f"![executions of {name}]({rel(film)})", "", f"Videos: {links}.", ""]
        else:
            lines += [f"### {name}", "", "No executions to show (no solved plans).", ""]
        trace = os.path.join(out_dir, f"trace_{name}.csv")
        r = subprocess.run([render, "--plans", p, "--trace", trace, "--trace-every", "10"], capture_output=True, text=True)
        if r.returncode == 0:
            traces.append((name, read_trace(trace)))
    if traces:
        with h5py.File(args.outcomes[0], "r") as f:
            nominal = float(f.attrs["nominal_friction"]) if "nominal_friction" in f.attrs else 0.5
            lo = float(f.attrs["eval_min_friction"]) if "eval_min_friction" in f.attrs else None
            hi = float(f.attrs["eval_max_friction"]) if "eval_max_friction" in f.attrs else None
        frictions = [s["friction"] for _, tr in traces for s in tr.values()]
        mu_range = (lo or min(frictions), hi or max(frictions))
        trace_png = stem + "_traces.png"
        plot_traces(traces, trace_png, nominal, mu_range)
        figures.append(trace_png)
        lines += ["## Part-tip traces (the paper's Fig. 4 view)", "",
                  "Each method's first solved plan: its planning particles (the final belief) simulated through the "
                  "plan, coloured by their friction, and replays at the evaluation interval's friction extremes "
                  "(nominal grasp offset, plan plus settle hold, dashed). Data from `rcap-render --trace`: "
                  + ", ".join(f"`trace_{n}.csv`" for n, _ in traces) + ".", "",
                  f"![part-tip traces]({rel(trace_png)})", ""]
    lines += [f"Rendering and traces took {time.monotonic() - start:.1f} s."]
    return lines


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", required=True)
    ap.add_argument("--curve", required=True)
    ap.add_argument("--rcap-stats", required=True)
    ap.add_argument("--plans", nargs="+", required=True)
    ap.add_argument("--outcomes", nargs="+", required=True)
    ap.add_argument("--parameter", default="friction")
    ap.add_argument("--ablation", help="rcap-stats curve CSV of MB-EST plan sets with different N")
    ap.add_argument("--ablation-plans", nargs="*", default=[])
    ap.add_argument("--table", help="rcap-stats table Markdown (named conditions)")
    ap.add_argument("--heatmap", help="rcap-stats heatmap CSV")
    ap.add_argument("--rcap-render", help="rcap-render binary (executions and tip traces; optional)")
    ap.add_argument("--render-fps", type=int, default=RENDER_FPS,
                    help=f"frames per second of the rendered executions (default {RENDER_FPS})")
    args = ap.parse_args()
    if len(args.plans) != len(args.outcomes):
        raise SystemExit("report.py: --plans and --outcomes must pair up")

    out_dir = os.path.dirname(os.path.abspath(args.out))
    stem = os.path.splitext(args.out)[0]
    rel = lambda p: os.path.relpath(p, out_dir)  # noqa: E731
    figures = []

    with h5py.File(args.plans[0], "r") as f:
        scenario, version = text(f.attrs["scenario"]), text(f.attrs["rcap_version"])
        mujoco = text(f.attrs["mujoco_version"])
    lines = [f"# rcap study: {scenario}", "",
             f"rcap {version}, MuJoCo {mujoco}. Made by `reports/report.py` from the files listed below.", "",
             "## Planning", ""]
    all_plans = args.plans + args.ablation_plans
    lines += [plan_summary.HEADER, plan_summary.RULE] + [plan_summary.row(p) for p in all_plans]
    planning_png = stem + "_planning.png"
    plot_planning(all_plans, planning_png)
    figures.append(planning_png)
    lines += ["", f"![planning per method]({rel(planning_png)})"]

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
        lo, hi = rcap_files.wilson(args.rcap_stats, k, n)
        lines.append(f"| {label(p)} | {plans} | {n} ({per} per plan) | {k} | {100.0 * k / n:.1f} % "
                     f"| [{100 * lo:.1f}, {100 * hi:.1f}] % | {vary} + grasp offset |")
    names = [m for m in counts if counts[m][1] > 0]
    if len(names) >= 2:
        lines += ["", "Fisher's exact test on the pooled executions: one-sided (A worse than B) and two-sided, "
                  "from `rcap-stats fisher`. Executions of one plan are correlated, so read these p values "
                  "as a screen; the bootstrap bands below account for the clustering.", "",
                  "| A | B | p (A worse) | p two-sided |", "|---|---|---|---|"]
        for i, a in enumerate(names):
            for b in names[i + 1:]:
                f = rcap_files.fisher(args.rcap_stats, counts[a], counts[b])
                less = rcap_files.format_p(f["p_less"], f["log10_p_less"])
                two = rcap_files.format_p(f["p_two_sided"], f["log10_p_two_sided"])
                lines.append(f"| {a} | {b} | {less} | {two} |")

    if len(names) >= 2:
        lines += ["", "Difference of the pooled success rates with a 95 % interval from a bootstrap that resamples "
                  "whole plans (`rcap-stats difference`):", "",
                  "| A | B | A − B (points) | 95 % plan bootstrap |", "|---|---|---|---|"]
        by_label = {label(p): o for p, o in zip(args.plans, args.outcomes)}
        for i, a in enumerate(names):
            for b in names[i + 1:]:
                d = rcap_files.difference(args.rcap_stats, by_label[b], by_label[a])
                lines.append(f"| {b} | {a} | {100 * float(d['difference']):+.1f} | "
                             f"[{100 * float(d['lower']):+.1f}, {100 * float(d['upper']):+.1f}] |")

    octaves = octave_table(args.outcomes, [label(p) for p in args.plans], args.parameter)
    if octaves:
        lines += ["", f"Success per octave of {args.parameter} (the evaluation interval in log2 octaves):", ""]
        lines += octaves

    cycle_rows, cycle_curves = cycle_table(zip(args.plans, args.outcomes))
    if cycle_curves:
        cycle_png = stem + "_cycle.png"
        plot_cycles(cycle_curves, cycle_png)
        figures.append(cycle_png)
        lines += ["", "## Success within a cycle time", "",
                  "What a cell that gives each attempt at most t seconds would see: the share of all executions "
                  "that succeeded within t. A goal-held execution that ends at its confirmed insertion ends when "
                  "its part has been held in the goal for the settle time; any other runs its whole plan and the "
                  "hold. Where executions end at the confirmed insertion, the plan cut after t seconds would succeed at "
                  "least as often as its column says (its motion until then is the same).",
                  ""] + cycle_rows + ["", f"![success within a cycle time]({rel(cycle_png)})"]

    calibration = {}
    table = []
    for p, o in zip(args.plans, args.outcomes):
        est, meas = plan_estimates(p), measured_per_plan(o)
        points = []
        for k in sorted(set(est) & set(meas)):
            (ek, en), (mk, mn) = est[k], meas[k]
            elo, ehi = rcap_files.wilson(args.rcap_stats, ek, en)
            mlo, mhi = rcap_files.wilson(args.rcap_stats, mk, mn)
            points.append((ek / en, mk / mn, elo, ehi, mlo, mhi))
            table.append(f"| {label(p)} | {k} | {ek}/{en} = {100 * ek / en:.1f} % [{100 * elo:.1f}, {100 * ehi:.1f}] | "
                         f"{mk}/{mn} = {100 * mk / mn:.1f} % [{100 * mlo:.1f}, {100 * mhi:.1f}] |")
        calibration[label(p)] = points
    if table:
        calibration_png = stem + "_calibration.png"
        plot_calibration(calibration, calibration_png)
        figures.append(calibration_png)
        inside = sum(1 for pts in calibration.values() for q in pts if q[4] <= q[0] <= q[5])
        total = sum(len(pts) for pts in calibration.values())
        lines += ["", "## Predicted vs measured robustness", "",
                  "Each solved plan carries a robustness estimate: at planning time it was executed under held-out "
                  "draws of the evaluation distribution (a stream of its own, never the planning particles nor "
                  "these replays' draws). Here it is set against the replays above, plan by plan "
                  f"({inside} of {total} estimates lie within the measured rate's Wilson interval).", "",
                  f"![calibration]({rel(calibration_png)})", "",
                  "| method | trajectory | predicted (Wilson 95 %) | measured (Wilson 95 %) |", "|---|---|---|---|"]
        lines += table

    curve_png = stem + f"_success_{args.parameter}.png"
    plot_curves(read_curves(args.curve), curve_png, args.parameter,
                "Success rate over the varied parameter (bands: bootstrap over plans, 95 %)")
    figures.append(curve_png)
    lines += ["", f"## Success rate over {args.parameter}", "",
              f"![success over {args.parameter}]({rel(curve_png)})", "",
              f"Data: `{rel(args.curve)}` (log2 bins; Wilson and bootstrap bands)."]

    if args.ablation:
        ablation_png = stem + "_ablation.png"
        plot_curves(read_curves(args.ablation), ablation_png, args.parameter,
                    "MB-EST success over the varied parameter, by particle count N")
        figures.append(ablation_png)
        lines += ["", "## Particle-count ablation", "",
                  "MB-EST plan sets made with different particle counts N, replayed on the same draws.", "",
                  "| N | executions | success rate | Wilson 95 % |", "|---|---|---|---|"]
        per_label = {}
        for r in csv_rows(args.ablation):
            k, n = per_label.get(r["label"], (0, 0))
            per_label[r["label"]] = (k + int(r["successes"]), n + int(r["count"]))
        for name, (k, n) in sorted(per_label.items(), key=lambda kv: int(kv[0].split("_N")[1])):
            if n == 0:
                lines.append(f"| {name.split('_N')[1]} | 0 | no solved plans | - |")
                continue
            lo, hi = rcap_files.wilson(args.rcap_stats, k, n)
            lines.append(f"| {name.split('_N')[1]} | {n} | {100.0 * k / n:.1f} % | [{100 * lo:.1f}, {100 * hi:.1f}] % |")
        lines += ["", f"![ablation]({rel(ablation_png)})", "", f"Data: `{rel(args.ablation)}`."]

    if args.table:
        with open(args.table) as f:
            table = f.read().strip()
        lines += ["", "## Named conditions (Table I)", "",
                  "Every plan executed under each named friction condition (grasp offset drawn per execution); "
                  "the conditions file maps names to friction values.", "", table, "",
                  f"Data: `{rel(args.table)}` and its CSV."]

    if args.heatmap:
        heat_png = stem + "_heatmap.png"
        xname, yname = plot_heatmaps(args.heatmap, heat_png)
        figures.append(heat_png)
        lines += ["", f"## Success over {xname} x {yname}", "", f"![heat map]({rel(heat_png)})", "",
                  f"Data: `{rel(args.heatmap)}` (log2 cells; empty cells had no executions)."]

    lines += executions_section(args, out_dir, stem, rel, figures)

    lines += ["", "## Inputs", ""]
    lines += [f"- `{p}`, `{o}`" for p, o in zip(args.plans, args.outcomes)]
    lines += [f"- `{p}`" for p in args.ablation_plans]
    tmp = args.out + ".tmp"
    with open(tmp, "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(tmp, args.out)
    print(f"wrote {args.out} and {len(figures)} figures")


if __name__ == "__main__":
    main()
