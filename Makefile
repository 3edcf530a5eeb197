# rcap: the two commands of the README, and the pieces they are made of.
#   make demo   set up, build, run the main job on the built-in default, print where its output is
#   make test   set up, build, run every test
SHELL := /bin/bash
.DEFAULT_GOAL := help
JOBS ?= $(shell nproc)
BUILD := build/release
ASAN_BUILD := build/asan
OUT ?= out/demo

.PHONY: help setup build test asan-test demo bench clean

help:
	@echo "make demo       set-up, build, small PEG study; prints where its output is"
	@echo "make test       set-up, build, all tests (ctest)"
	@echo "make asan-test  all tests under AddressSanitizer + UndefinedBehaviorSanitizer"
	@echo "make bench      propagation benchmark vs mujoco-testspeed (docs/PERFORMANCE.md)"

setup:
	@scripts/setup.sh

build: setup
	@cmake --preset release > /dev/null
	@cmake --build $(BUILD) -j $(JOBS)

test: build
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

asan-test: setup
	@cmake --preset asan > /dev/null
	@cmake --build $(ASAN_BUILD) -j $(JOBS)
	@cd $(ASAN_BUILD) && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
	  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 ctest --output-on-failure -j $(JOBS)

demo: build
	@$(BUILD)/planner/rcap-simulate --scenario peg --particles 8 --uncertainty all --seed 1 --out $(OUT)
	@echo "demo output: $(OUT)/"

bench: build
	@scripts/bench.sh

clean:
	rm -rf build out
