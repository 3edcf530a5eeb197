# Scheduled robustness benchmark: plans and replays the 'benchmark' preset (pipelines/presets/
# benchmark.mk), writes the report, and fails when a (scenario, method) success rate dropped
# significantly against the committed baseline (rcap-stats gate, one-sided Fisher, alpha 0.01).
# The report, its figures and data, and the new counts (gate_counts.csv: copy it over
# data/baselines/benchmark_peg.csv to accept a change) are kept as an artifact either way.
name: robustness-benchmark

on:
  schedule:
    - cron: "17 3 * * 1"   # Mondays 03:17 UTC
  workflow_dispatch:
    inputs:
      alpha:
        description: "significance level of the regression gate"
        default: "0.01"

jobs:
  benchmark:
    runs-on: ubuntu-latest
    container: debian:bookworm   # MuJoCo 2.2.2 is Debian's libmujoco-dev
    timeout-minutes: 90
    steps:
      - name: Install git (for checkout) and make
        run: apt-get update && apt-get install -y --no-install-recommends git make ca-certificates
      - uses: actions/checkout@v4
      - name: Set up, build, plan, replay, report, gate
        run: make robustness-benchmark GATE_ALPHA=${{ github.event.inputs.alpha || '0.01' }}
      - name: Keep the report
        if: always()
        uses: actions/upload-artifact@v4
        with:
          name: robustness-report-${{ github.run_number }}
          path: |
            out/benchmark/*.md
            out/benchmark/*.png
            out/benchmark/*.csv
            out/benchmark/gate.txt
          if-no-files-found: warn
