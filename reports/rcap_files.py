"""Shared readers of rcap's files and rcap-stats' machine-readable output, for the report scripts.

Statistics come from rcap-stats (one implementation, tested against reference values): its
`--format csv` records are read here, never its human text. HDF5 files are read with h5py
(Debian's, run with /usr/bin/python3).
"""
import csv
import io
import subprocess

import h5py
import numpy as np


def text(v):
    """An HDF5 string attribute as str (h5py gives bytes or str depending on how it was written)."""
    return v.decode() if isinstance(v, bytes) else str(v)


def label(path):
    """The method label of a plans or outcomes file: METHOD_NN (e.g. mbest_N10)."""
    with h5py.File(path, "r") as f:
        return f"{text(f.attrs['method'])}_N{int(f.attrs['particles'])}"


def outcome_counts(path):
    """(successes, executions, plans replayed, varied parameters, executions per plan) of an outcomes file."""
    with h5py.File(path, "r") as f:
        s = f["outcomes"]["success"][:]
        plans = len(np.unique(f["outcomes"]["plan"][:])) if len(s) else 0
        return int(s.sum()), int(len(s)), plans, text(f.attrs["vary"]), int(f.attrs["executions_per_plan"])


def csv_rows(path):
    """The rows of an rcap CSV file as dicts (comment lines starting with '#' skipped)."""
    with open(path) as f:
        return list(csv.DictReader(r for r in f if not r.startswith("#")))


def _record(rcap_stats, args):
    out = subprocess.run([rcap_stats, *args, "--format", "csv"], check=True, capture_output=True, text=True).stdout
    rows = list(csv.DictReader(io.StringIO(out)))
    if len(rows) != 1:
        raise RuntimeError(f"rcap-stats {' '.join(args)}: expected one CSV record, got {len(rows)}")
    return rows[0]


def _numbers(record):
    out = {}
    for k, v in record.items():
        try:
            out[k] = int(v)
        except ValueError:
            try:
                out[k] = float(v)
            except ValueError:
                out[k] = v
    return out


def interval(rcap_stats, k, n):
    """`rcap-stats interval K/N`: rate, Wilson and Clopper-Pearson 95 % bounds (dict of numbers)."""
    return _numbers(_record(rcap_stats, ["interval", f"{k}/{n}"]))


def wilson(rcap_stats, k, n):
    """The Wilson 95 % interval (lower, upper) of K/N, from rcap-stats."""
    r = interval(rcap_stats, k, n)
    return r["wilson_lower"], r["wilson_upper"]


def fisher(rcap_stats, a, b):
    """`rcap-stats fisher A B` for counts a = (successes, trials), b likewise: p values (p_less: A worse
    than B, p_greater, p_two_sided), their log10, rates and Wilson bounds (dict of numbers)."""
    return _numbers(_record(rcap_stats, ["fisher", f"{a[0]}/{a[1]}", f"{b[0]}/{b[1]}"]))


def format_p(p, log10_p):
    """A p value for a table, 6 significant digits; below double precision from its log10
    (e.g. 1e-725 stays 1e-725, not 0)."""
    if p > 0 or not np.isfinite(log10_p):
        return f"{p:.6g}"
    exponent = int(np.floor(log10_p))
    mantissa = 10 ** (log10_p - exponent)
    if mantissa >= 9.999995:  # would print as "10.00000e..."
        mantissa, exponent = mantissa / 10, exponent + 1
    m = f"{mantissa:.5f}".rstrip("0").rstrip(".")  # 6 significant digits, as %g drops trailing zeros
    return f"{m}e{exponent:+04d}"


def difference(rcap_stats, a_path, b_path):
    """`rcap-stats difference A B`: pooled rate of A minus B with its plan-bootstrap 95 % interval."""
    return _numbers(_record(rcap_stats, ["difference", a_path, b_path]))
