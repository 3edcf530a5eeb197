# rcap: the two commands of the README, and the pieces they are made of.
#   make demo   set up, build, run the main job on the built-in default, print where its output is
#   make test   set up, build, run every test
SHELL := /bin/bash
.DEFAULT_GOAL := help
JOBS ?= $(shell nproc)
BUILD := build/release
ASAN_BUILD := build/asan
OUT ?= out/demo

BENCHMARK_OUT ?= out/benchmark
BASELINE ?= data/baselines/benchmark_peg.csv
GATE_ALPHA ?= 0.01

.PHONY: help setup build test asan-test demo smoke bench mutants slurm-test robustness-benchmark robustness-gate clean

help:
	@echo "make demo       set-up, build, small PEG study (plan, evaluate, stats, report); prints where it is"
	@echo "make smoke      the same pipeline at smoke scale (about a minute)"
	@echo "make test       set-up, build, all tests (ctest)"
	@echo "make asan-test  all tests under AddressSanitizer + UndefinedBehaviorSanitizer"
	@echo "make bench      propagation benchmark vs mujoco-testspeed (docs/PERFORMANCE.md)"
	@echo "make slurm-test the pipeline on a one-node Slurm cluster equals the local run (docs/SCALE.md)"
	@echo "make robustness-benchmark"
	@echo "                the scheduled benchmark: preset 'benchmark', report, regression gate against"
	@echo "                \$$(BASELINE) (exit 4 on a significant drop; BENCHMARK_OUT, GATE_ALPHA)"
	@echo "make robustness-gate   the gate alone on the outcomes in \$$(BENCHMARK_OUT)"
	@echo "make mutants    mutation check: deliberately broken builds that the tests must catch"

setup:
	@scripts/setup.sh

build: setup
	@cmake --preset release > /dev/null
	@cmake --build $(BUILD) -j $(JOBS)

test: build
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# Not under the sanitizers (docs/TESTING.md says why each): tests labelled `no_asan` (the pipelines,
# which run the same binaries that the command-line tests check under ASan) and ASAN_EXCLUDE, long
# repeats of physics and planning whose code faster tests cover under ASan.
ASAN_EXCLUDE := ^(Methods/PuzzleBeliefPlanningTest\.|PegPlanningTest\.SameSeedSamePlanForOneAndTwoThreads$$|RobustPlanningTest\.MbestPlansBeatEstOnHeldOutDrawsAndTheirEstimatesAgree$$|FaultsTest\.AKilledEvaluationLeavesNothingAtOutAndResumesToTheSameFile$$)

asan-test: setup
	@cmake --preset asan > /dev/null
	@cmake --build $(ASAN_BUILD) -j $(JOBS)
	@cd $(ASAN_BUILD) && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
	  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan_suppressions.txt \
	  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 ctest --output-on-failure -j $(JOBS) \
	  -LE no_asan -E '$(ASAN_EXCLUDE)'

demo: build
	@$(MAKE) --no-print-directory -f pipelines/study.mk PRESET=demo OUT=$(OUT) BIN=$(BUILD)
	@echo "demo report: $(OUT)/report.md (figures and data next to it)"

smoke: build
	@$(MAKE) --no-print-directory -f pipelines/study.mk PRESET=smoke OUT=out/smoke BIN=$(BUILD)

# The pipeline on a one-node Slurm cluster against the local run (also in make test).
slurm-test: build
	@bash tests/pipelines/slurm_test.sh $(CURDIR) $(CURDIR)/$(BUILD)

bench: build
	@scripts/bench.sh

# Mutation check (docs/TESTING.md): broken variants built in a scratch copy; every one must be killed.
mutants: setup
	@scripts/mutants.sh

# The report is made first, so it exists (e.g. as a CI artifact) whatever the gate decides.
robustness-benchmark: build
	@$(MAKE) --no-print-directory -f pipelines/study.mk PRESET=benchmark OUT=$(BENCHMARK_OUT) BIN=$(BUILD)
	@$(MAKE) --no-print-directory robustness-gate

# The gate alone, on the outcomes already in $(BENCHMARK_OUT): its exit status (4 on a regression)
# fails the make through the pipe to tee.
robustness-gate:
	@set -o pipefail; $(BUILD)/stats/rcap-stats gate --alpha $(GATE_ALPHA) --baseline $(BASELINE) \
	  --current $(BENCHMARK_OUT)/outcomes_*.h5 --write-counts $(BENCHMARK_OUT)/gate_counts.csv \
	  | tee $(BENCHMARK_OUT)/gate.txt

clean:
	rm -rf build out
