"""Compares two rcap HDF5 files dataset by dataset and attribute by attribute (bitwise for numbers,
NaN equal to NaN). Wall times, elapsed times and provenance (command line, version, input paths and
hashes) are skipped; attributes present in only the newer file are reported but do not count as a
difference (a format may gain attributes without changing a result). A plans file's progress group of
format 3 or before (one column per key) against one of format 4 (the key matrix `keys` and its
`key_names`) is compared by content: each named key against the old column of its name, and every old
key column the new file does not name (a key the ranking did not use) must be zero throughout.

    /usr/bin/python3 reports/h5_compare.py OLD.h5 NEW.h5     # exit 0: same, 1: different
"""
import sys

import h5py
import numpy as np

SKIP = {"wall_time_s", "elapsed_s", "command_line", "rcap_version", "plans_file", "plans_hash_fnv1a64",
        "format_version", "mujoco_version",
        "main"}  # /mjcf@main: the main MJCF file's path as loaded (the texts and fingerprint are compared)


def same_value(a, b):
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        a, b = np.asarray(a), np.asarray(b)
        if a.shape != b.shape or a.dtype.kind != b.dtype.kind:
            return False
        if a.dtype.kind == "f":
            return bool(np.array_equal(a, b, equal_nan=True))
        return bool(np.array_equal(a, b))
    if isinstance(a, float) and isinstance(b, float) and np.isnan(a) and np.isnan(b):
        return True
    return a == b


LEGACY_PROGRESS_KEYS = ("entered_count", "near_count", "goal_fraction", "mean_goal_distance_m")


def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def compare(old, new):
    problems, notes = [], []

    def legacy_progress(path, x, y):
        for k in ("iteration", "node"):
            if not same_value(x[k][()], y[k][()]):
                problems.append(f"{path}/{k}: values differ")
        names = [k for k in text(y.attrs["key_names"]).split(",") if k]
        keys = y["keys"][()]
        if keys.shape != (x["iteration"].shape[0], len(names)):
            problems.append(f"{path}/keys: shape {keys.shape}, old file has {x['iteration'].shape[0]} rows")
            return
        for j, k in enumerate(names):
            if k not in x or not same_value(x[k][()].astype(np.float64), keys[:, j]):
                problems.append(f"{path}/keys: key {k} differs from the old column")
        for k in LEGACY_PROGRESS_KEYS:
            if k in x and k not in names and np.any(x[k][()] != 0):
                problems.append(f"{path}/{k}: not a key of the new file, but not zero in the old")
        notes.append(f"{path}: old progress columns compared with the new key matrix by name")

    def attrs(path, x, y):
        for k in x.attrs:
            if k in SKIP:
                continue
            if k not in y.attrs:
                problems.append(f"{path}@{k}: missing in the new file")
            elif not same_value(x.attrs[k], y.attrs[k]):
                problems.append(f"{path}@{k}: {x.attrs[k]!r} != {y.attrs[k]!r}")
        for k in y.attrs:
            if k not in x.attrs and k not in SKIP:
                notes.append(f"{path}@{k}: new attribute")

    def walk(path, x, y):
        attrs(path, x, y)
        for k in x:
            if k in SKIP:
                continue
            p = f"{path}/{k}"
            if k not in y:
                problems.append(f"{p}: missing in the new file")
            elif k == "progress" and isinstance(x[k], h5py.Group) and "keys" in y[k] and "keys" not in x[k]:
                legacy_progress(p, x[k], y[k])
            elif isinstance(x[k], h5py.Group):
                walk(p, x[k], y[k])
            elif not same_value(x[k][()], y[k][()]):
                problems.append(f"{p}: values differ")
        for k in y:
            if k not in x and k not in SKIP:
                notes.append(f"{path}/{k}: new in the new file")

    walk("", old, new)
    return problems, notes


def main():
    with h5py.File(sys.argv[1], "r") as a, h5py.File(sys.argv[2], "r") as b:
        problems, notes = compare(a, b)
    for n in notes:
        print("  note:", n)
    for p in problems:
        print("  differs:", p)
    sys.exit(1 if problems else 0)


if __name__ == "__main__":
    main()
