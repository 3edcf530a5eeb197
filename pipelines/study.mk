# rcap study pipeline: plan -> evaluate -> stats -> report, as file targets.
#
#   make -f pipelines/study.mk PRESET=demo          # out/demo/report.md
#   make -f pipelines/study.mk PRESET=smoke OUT=/tmp/s
#
# Every output is written by its tool to NAME.tmp and renamed when complete; .DELETE_ON_ERROR removes
# a target whose recipe failed. Presets (pipelines/presets/*.mk) and the scenario file are
# prerequisites, so changing them re-runs what depends on them.
.DELETE_ON_ERROR:
.SUFFIXES:
SHELL := /bin/bash

PRESET ?= demo
PRESET_FILE := pipelines/presets/$(PRESET).mk
include $(PRESET_FILE)

BIN ?= build/release
OUT ?= out/$(PRESET)
SCENARIO_INI := data/scenarios/$(SCENARIO)/$(SCENARIO).ini
METHODS ?= est best mbest
PLANS := $(foreach m,$(METHODS),$(OUT)/plans_$(m).h5)
OUTCOMES := $(foreach m,$(METHODS),$(OUT)/outcomes_$(m).h5)
CONFIG := $(SCENARIO_INI) $(PRESET_FILE) pipelines/study.mk

.PHONY: all
all: $(OUT)/report.md

$(OUT):
	mkdir -p $@

# EST plans with one nominal particle; the belief planners with N particles.
$(OUT)/plans_%.h5: $(CONFIG) | $(OUT)
	$(BIN)/planner/rcap-plan --scenario $(SCENARIO) --method $* --particles $(PARTICLES) \
	  --trajectories $(TRAJECTORIES) --seed $(SEED) --time-budget $(TIME_BUDGET_S) --max-iterations $(MAX_ITERATIONS) \
	  $(if $(filter mbest,$*),--draw-scale $(MBEST_DRAW_SCALE)) --out $@

$(OUT)/outcomes_%.h5: $(OUT)/plans_%.h5
	$(BIN)/evaluator/rcap-evaluate --plans $< --vary $(VARY) --executions $(EXECUTIONS) --seed $(SEED) --out $@

$(OUT)/curve_friction.csv: $(OUTCOMES)
	$(BIN)/stats/rcap-stats curve --param friction --bins $(BINS) --bootstrap $(BOOTSTRAP) --seed $(SEED) \
	  --out $@ $^

$(OUT)/report.md: $(OUT)/curve_friction.csv $(PLANS) $(OUTCOMES) reports/report.py reports/plan_summary.py
	/usr/bin/python3 reports/report.py --out $@ --curve $< --rcap-stats $(BIN)/stats/rcap-stats \
	  --plans $(PLANS) --outcomes $(OUTCOMES)
