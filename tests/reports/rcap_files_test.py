#!/usr/bin/python3
"""reports/rcap_files.py against reference values (../shared/STATS_REFERENCE.md: R's fisher.test and
binom.test) through a real rcap-stats, and format_p against rcap-stats' own text formatting.

usage: /usr/bin/python3 tests/reports/rcap_files_test.py SOURCE_DIR RCAP_STATS
"""
import math
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(sys.argv[1], "reports"))
import rcap_files  # noqa: E402

STATS = sys.argv[2]
failures = []


def check(name, ok, detail=""):
    if not ok:
        failures.append(f"{name}: {detail}")


def close(name, got, want, tol):
    check(name, abs(got - want) <= tol, f"got {got!r}, want {want!r} (tolerance {tol})")


lo, hi = rcap_files.wilson(STATS, 23, 30)
close("wilson 23/30 lower", lo, 0.590717, 1e-6)
close("wilson 23/30 upper", hi, 0.882076, 1e-6)
lo, hi = rcap_files.wilson(STATS, 0, 30)
close("wilson 0/30 lower", lo, 0.0, 1e-12)
close("wilson 0/30 upper", hi, 0.113513, 1e-6)
r = rcap_files.interval(STATS, 29, 30)
close("clopper-pearson 29/30", r["clopper_pearson_lower"], 0.827831, 1e-6)
check("interval counts are ints", r["successes"] == 29 and r["trials"] == 30, repr(r))

f = rcap_files.fisher(STATS, (23, 30), (29, 30))
close("fisher less", f["p_less"], 0.02615742193, 1e-10)
close("fisher greater", f["p_greater"], 0.9977124688, 1e-9)
close("fisher two-sided", f["p_two_sided"], 0.05231484386, 1e-10)
f = rcap_files.fisher(STATS, (94, 120), (113, 120))
close("fisher less 94/120 vs 113/120", f["p_less"], 2.821252287e-4, 1e-12)

# Underflow: rcap-stats' text prints p from log10 p; format_p must print the same.
f = rcap_files.fisher(STATS, (3000, 10000), (9900, 10000))
check("p underflows", f["p_less"] == 0.0, repr(f["p_less"]))
text = subprocess.run([STATS, "fisher", "3000/10000", "9900/10000"], check=True, capture_output=True,
                      text=True).stdout
line = next(l for l in text.splitlines() if l.strip().startswith("one-sided less"))
want = line.split("p = ")[1].split()[0]
check("format_p of an underflowed p", rcap_files.format_p(f["p_less"], f["log10_p_less"]) == want,
      f"{rcap_files.format_p(f['p_less'], f['log10_p_less'])} vs rcap-stats' {want}")
check("format_p 0.0523148", rcap_files.format_p(0.05231484386, math.log10(0.05231484386)) == "0.0523148")
check("format_p 1e-400", rcap_files.format_p(0.0, -400.0) == "1e-400", rcap_files.format_p(0.0, -400.0))
check("format_p rounding up", rcap_files.format_p(0.0, -399.0000000001) == "1e-399",
      rcap_files.format_p(0.0, -399.0000000001))
check("format_p 5.36111e-852", rcap_files.format_p(0.0, -851.270745501139) == "5.36111e-852",
      rcap_files.format_p(0.0, -851.270745501139))

# A bad count is rcap-stats' error, raised, not parsed as a number.
try:
    rcap_files.interval(STATS, 31, 30)
    failures.append("31/30 was accepted")
except subprocess.CalledProcessError as e:
    check("bad count exits 2", e.returncode == 2, str(e.returncode))

if failures:
    print("FAILED:\n  " + "\n  ".join(failures))
    sys.exit(1)
print("rcap_files: all checks passed")
