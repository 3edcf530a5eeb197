#!/usr/bin/python3
"""Checks the scheduled robustness workflow (.github/workflows/robustness.yml) against the repository:
it is valid YAML with a schedule, runs `make robustness-benchmark`, keeps the report as an artifact,
and the make target, preset and baseline it relies on exist and expand (make -n).

usage: /usr/bin/python3 tests/ci/check_workflow.py REPO_ROOT BUILD_DIR
"""
import os
import re
import subprocess
import sys

import yaml


def fail(message):
    print(f"check_workflow: {message}", file=sys.stderr)
    sys.exit(1)


def main(root, build):
    path = os.path.join(root, ".github/workflows/robustness.yml")
    with open(path) as f:
        wf = yaml.safe_load(f)
    triggers = wf.get("on", wf.get(True))  # YAML 1.1 reads the key `on` as True
    if not triggers or "schedule" not in triggers:
        fail(f"{path}: no 'on: schedule'")
    for entry in triggers["schedule"]:
        if len(entry["cron"].split()) != 5:
            fail(f"{path}: cron '{entry['cron']}' does not have 5 fields")
    steps = [s for job in wf["jobs"].values() for s in job["steps"]]
    runs = " ".join(s.get("run", "") for s in steps)
    if "make robustness-benchmark" not in runs:
        fail(f"{path}: no step runs 'make robustness-benchmark'")
    uploads = [s for s in steps if str(s.get("uses", "")).startswith("actions/upload-artifact")]
    if not uploads or uploads[0].get("if") != "always()":
        fail(f"{path}: the report must be uploaded with if: always()")
    if "out/benchmark" not in uploads[0]["with"]["path"]:
        fail(f"{path}: the artifact does not contain out/benchmark")

    # The target, preset and baseline the workflow relies on.
    dry = subprocess.run(["make", "-n", "-C", root, "robustness-benchmark", f"BUILD={build}"],
                         capture_output=True, text=True)
    if dry.returncode != 0:
        fail(f"make -n robustness-benchmark failed: {dry.stderr}")
    baseline = re.search(r"--baseline (\S+)", dry.stdout)
    if not baseline or not os.path.isfile(os.path.join(root, baseline.group(1))):
        fail(f"baseline file missing: {baseline.group(1) if baseline else '(none)'}")
    with open(os.path.join(root, baseline.group(1))) as f:
        keys = [line.split(",")[0] for line in f if line.strip() and not line.startswith(("#", "key,"))]
    # The keys the preset's run writes: scenario/method_NX for EST (N = 1) and the belief planners.
    preset = {}
    with open(os.path.join(root, "pipelines", "presets", "benchmark.mk")) as f:
        for line in f:
            m = re.match(r"^([A-Z_]+)\s*\??:?=\s*(.*?)\s*$", line)
            if m:
                preset[m.group(1)] = m.group(2)
    scenario, particles = preset.get("SCENARIO", "peg"), preset.get("PARTICLES")
    if not particles:
        fail("pipelines/presets/benchmark.mk sets no PARTICLES")
    expected = sorted(f"{scenario}/{m}_N{1 if m == 'est' else particles}"
                      for m in preset.get("METHODS", "est best mbest").split())
    if sorted(keys) != expected:
        fail(f"baseline keys {sorted(keys)} do not match the benchmark preset's {expected}: "
             "replace the baseline with a run's gate_counts.csv")
    study = subprocess.run(["make", "-n", "-C", root, "-f", "pipelines/study.mk", "PRESET=benchmark",
                            "OUT=/nonexistent/benchmark", f"BIN={build}"], capture_output=True, text=True)
    if study.returncode != 0 or "rcap-stats table" not in study.stdout or "report.py" not in study.stdout:
        fail(f"the benchmark preset does not expand to a full study: {study.stderr}")
    print("check_workflow: ok")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        fail(__doc__)
    main(sys.argv[1], sys.argv[2])
