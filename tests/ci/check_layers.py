#!/usr/bin/python3
"""Checks that rcap's layers depend one way (docs/ARCHITECTURE.md): every #include of a project
header in a library or app source must point to the file's own layer or one it may use, and the
base, formats and stats layers must not include MuJoCo, OpenMP or HDF5 headers they do not own.
Prints each offending include (file:line) and exits 1; exits 0 when the tree is clean.

usage: /usr/bin/python3 tests/ci/check_layers.py REPO_ROOT
"""
import os
import re
import sys

# Layer of a source directory, and the layers it may include.
LAYERS = {
    "planner/base": ("base", {"base"}),
    "planner/sim": ("sim", {"base", "sim"}),
    "planner/io": ("formats", {"base", "formats"}),
    "planner/est": ("engine", {"base", "sim", "formats", "engine"}),
    "planner/apps": ("apps", {"base", "sim", "formats", "engine"}),
    "planner/bench": ("apps", {"base", "sim"}),
    "planner/tools": ("apps", {"base", "sim"}),
    "evaluator": ("evaluator", {"base", "sim", "formats", "evaluator"}),
    "stats": ("stats", {"base", "formats", "stats"}),
    # Rendering sits on top: it may use the evaluator; nothing may use it.
    "render": ("render", {"base", "sim", "formats", "evaluator", "render"}),
    "render/apps": ("apps", {"base", "sim", "formats", "evaluator", "render"}),
    # The OMPL cross-check sits on the engine: it wraps the engine's components; nothing may use it.
    "ompl_bridge": ("ompl_bridge", {"base", "sim", "formats", "engine", "ompl_bridge"}),
    "ompl_bridge/apps": ("apps", {"base", "sim", "formats", "engine", "ompl_bridge"}),
}
# External headers a layer must not include (MuJoCo only in sim and above, HDF5 only in formats).
FORBIDDEN = {
    "base": ("mujoco/", "omp.h", "hdf5.h"),
    "formats": ("mujoco/", "omp.h"),
    "stats": ("mujoco/", "hdf5.h"),
}
# OMPL only in the bridge (and its apps).
for _layer in ("base", "sim", "formats", "engine", "evaluator", "stats", "render"):
    FORBIDDEN[_layer] = FORBIDDEN.get(_layer, ()) + ("ompl/",)
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^">]+)[">]')


def layer_of_path(path):
    best = None
    for prefix in LAYERS:
        if path == prefix or path.startswith(prefix + "/"):
            if best is None or len(prefix) > len(best):
                best = prefix
    return best


def main(root):
    problems = []
    for prefix in LAYERS:
        for dirpath, _, files in os.walk(os.path.join(root, prefix)):
            for name in sorted(files):
                if not name.endswith((".h", ".cc")):
                    continue
                path = os.path.relpath(os.path.join(dirpath, name), root)
                own, allowed = LAYERS[layer_of_path(path)]
                with open(os.path.join(root, path)) as f:
                    for number, line in enumerate(f, 1):
                        m = INCLUDE.match(line)
                        if not m:
                            continue
                        target = m.group(1)
                        for bad in FORBIDDEN.get(own, ()):
                            if target.startswith(bad):
                                problems.append(f"{path}:{number}: layer '{own}' must not include <{target}>")
                        target_prefix = layer_of_path(os.path.dirname(target))
                        if target_prefix is None:
                            continue  # a system or third-party header
                        target_layer = LAYERS[target_prefix][0]
                        if target_layer == "apps":
                            problems.append(f"{path}:{number}: includes an app's file {target}")
                        elif target_layer not in allowed:
                            problems.append(f"{path}:{number}: layer '{own}' includes {target} (layer "
                                            f"'{target_layer}'); it may use {sorted(allowed)}")
    for p in problems:
        print(p)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
