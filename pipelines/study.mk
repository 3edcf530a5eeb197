# rcap study pipeline: plan -> evaluate -> stats -> report, as file targets.
#
#   make -f pipelines/study.mk PRESET=demo          # out/demo/report.md
#   make -f pipelines/study.mk PRESET=smoke OUT=/tmp/s
#
# Every output is written by its tool to NAME.tmp and renamed when complete; .DELETE_ON_ERROR removes
# a target whose recipe failed. Presets (pipelines/presets/*.mk), the scenario's INI and MJCF files,
# the robots' MJCF files, the conditions file and the binaries are prerequisites, so changing them
# re-runs what depends on them. pipelines/README.md lists the variables.
.DELETE_ON_ERROR:
.SUFFIXES:
SHELL := /bin/bash

PRESET ?= demo
PRESET_FILE := pipelines/presets/$(PRESET).mk
include $(PRESET_FILE)
# Scenario-specific settings (what varies, which figures), e.g. pipelines/scenarios/elastic.mk.
SCENARIO_SETTINGS := $(wildcard pipelines/scenarios/$(SCENARIO).mk)
ifneq ($(SCENARIO_SETTINGS),)
include $(SCENARIO_SETTINGS)
endif

BIN ?= build/release
OUT ?= out/$(PRESET)
# The data directory the tools read the scenario from (rcap::DataDir(): $RCAP_DATA_DIR, else data/).
DATA_DIR := $(if $(RCAP_DATA_DIR),$(RCAP_DATA_DIR),data)
SCENARIO_INI := $(DATA_DIR)/scenarios/$(SCENARIO)/$(SCENARIO).ini
METHODS ?= est best mbest
# N of the belief planners (B-EST, MB-EST); empty: the scenario's belief.particles (peg.ini: 20).
PARTICLES ?=
# Particle-count ablation (the paper's Fig. 8): extra MB-EST plan sets with these N (empty: none),
# planned without augmentation (validation rounds 0), so N stays what it says.
ABLATION_PARTICLES ?=
ABLATION_TRAJECTORIES ?= $(TRAJECTORIES)
# Named friction conditions for the Table-I table (empty: no table), executions per plan and condition.
CONDITIONS ?=
CONDITION_EXECUTIONS ?= 10
# Parameter of the success curves (friction, stiffness or damping).
CURVE_PARAM ?= friction
# Heat map over two varied parameters, e.g. "stiffness damping" (empty: none).
HEATMAP ?=
HEATMAP_BINS ?= 16

# MB-EST's draw scale (empty: the scenario's belief.scale); augmentation rounds of the main plan sets
# (empty: the scenario's validation.rounds); extra rcap-plan flags for every plan set.
MBEST_DRAW_SCALE ?=
ROUNDS ?=
PLAN_FLAGS ?=
# How every method's plans are made to be executed and are replayed: open-loop or goal-held (held once
# the part is in the goal, docs/PLANNING.md); empty: the scenario's goal.hold. The replays follow the
# plans file.
EXECUTION ?=
# Where the stages run (docs/SCALE.md): local (the default), or slurm: planning and replays as job
# arrays of PLAN_SHARDS and EVAL_SHARDS shards (rcap-plan/rcap-evaluate --shard) merged by a dependent
# rcap-merge job, statistics and the report as jobs; every recipe waits for its jobs, so make's logic
# and -j work unchanged. Resources per task: RCAP_SLURM_CPUS, RCAP_SLURM_MEM, RCAP_SLURM_TIME, RCAP_SLURM_PARTITION,
# RCAP_SLURM_ACCOUNT (scripts/slurm_stage.sh). Logs per task in OUT/slurm/.
SCHEDULER ?= local
RCAP_SLURM_CPUS ?= 2
RCAP_SLURM_MEM ?= 1G
RCAP_SLURM_TIME ?= 60
export RCAP_SLURM_CPUS RCAP_SLURM_MEM RCAP_SLURM_TIME RCAP_SLURM_PARTITION RCAP_SLURM_ACCOUNT RCAP_SBATCH_FLAGS
PLAN_SHARDS ?= $(TRAJECTORIES)
EVAL_SHARDS ?= 4
ifeq ($(SCHEDULER),slurm)
STAGE_LOGS = $(OUT)/slurm/$(subst /,_,$(patsubst $(OUT)/%,%,$@))
STAGE_PLAN = scripts/slurm_stage.sh array --shards $(PLAN_SHARDS) --merge $(BIN)/planner/rcap-merge --logs $(STAGE_LOGS) --
STAGE_EVAL = scripts/slurm_stage.sh array --shards $(EVAL_SHARDS) --resume --merge $(BIN)/planner/rcap-merge \
  --logs $(STAGE_LOGS) --
STAGE_JOB = scripts/slurm_stage.sh job --logs $(STAGE_LOGS) --
else ifneq ($(SCHEDULER),local)
$(error SCHEDULER must be local or slurm, not '$(SCHEDULER)')
endif

# An empty TIME_BUDGET_S or MAX_ITERATIONS passes no flag: that key of the scenario's [budget] holds.
PLAN = $(BIN)/planner/rcap-plan --scenario $(SCENARIO) --seed $(SEED) \
  $(if $(TIME_BUDGET_S),--time-budget $(TIME_BUDGET_S)) $(if $(MAX_ITERATIONS),--max-iterations $(MAX_ITERATIONS)) \
  $(if $(EXECUTION),--execution $(EXECUTION)) $(PLAN_FLAGS)
MBEST_SCALE_FLAG = $(if $(MBEST_DRAW_SCALE),--draw-scale $(MBEST_DRAW_SCALE))
EVALUATE = $(BIN)/evaluator/rcap-evaluate --seed $(SEED)
STATS = $(BIN)/stats/rcap-stats

PLANS := $(foreach m,$(METHODS),$(OUT)/plans_$(m).h5)
OUTCOMES := $(foreach m,$(METHODS),$(OUT)/outcomes_$(m).h5)
ABLATION_PLANS := $(foreach n,$(ABLATION_PARTICLES),$(OUT)/ablation/plans_mbest_N$(n).h5)
ABLATION_OUTCOMES := $(foreach n,$(ABLATION_PARTICLES),$(OUT)/ablation/outcomes_mbest_N$(n).h5)
CONDITION_OUTCOMES := $(if $(CONDITIONS),$(foreach m,$(METHODS),$(OUT)/conditions_$(m).h5))
# What a plan depends on: the scenario (its INI, every MJCF file in its directory and every robot's
# MJCF under robots/, which the scenario includes), the preset, the pipeline and the planner binary;
# replays depend on the plans and rcap-evaluate, statistics on the outcomes and rcap-stats. The
# binaries are found with $(wildcard), so a missing build is made by the caller (make demo), not here.
SCENARIO_MJCF := $(wildcard $(DATA_DIR)/scenarios/$(SCENARIO)/*.xml $(DATA_DIR)/robots/*/*.xml)
CONFIG := $(SCENARIO_INI) $(SCENARIO_MJCF) $(PRESET_FILE) $(SCENARIO_SETTINGS) pipelines/study.mk \
  $(wildcard $(BIN)/planner/rcap-plan)
STATS_BIN := $(wildcard $(BIN)/stats/rcap-stats)
HEATMAP_X := $(word 1,$(HEATMAP))
HEATMAP_Y := $(word 2,$(HEATMAP))
HEATMAP_CSV := $(if $(HEATMAP),$(OUT)/heatmap_$(HEATMAP_X)_$(HEATMAP_Y).csv)
CURVE_CSV := $(OUT)/curve_$(CURVE_PARAM).csv
ABLATION_CSV := $(if $(ABLATION_PARTICLES),$(OUT)/ablation_$(CURVE_PARAM).csv)
TABLE_MD := $(if $(CONDITIONS),$(OUT)/table_conditions.md)

.PHONY: all
all: $(OUT)/report.md

$(OUT) $(OUT)/ablation:
	mkdir -p $@

# EST plans with one nominal particle; the belief planners with N = PARTICLES particles (empty: the
# scenario's belief.particles).
$(OUT)/plans_%.h5: $(CONFIG) | $(OUT)
	$(STAGE_PLAN) $(PLAN) --method $* $(if $(PARTICLES),--particles $(PARTICLES)) --trajectories $(TRAJECTORIES) $(if $(ROUNDS),--rounds $(ROUNDS)) \
	  $(if $(filter mbest,$*),$(MBEST_SCALE_FLAG)) --out $@

$(OUT)/ablation/plans_mbest_N%.h5: $(CONFIG) | $(OUT)/ablation
	$(STAGE_PLAN) $(PLAN) --method mbest --particles $* --trajectories $(ABLATION_TRAJECTORIES) \
	  $(MBEST_SCALE_FLAG) --rounds 0 --out $@

EVALUATE_BIN := $(wildcard $(BIN)/evaluator/rcap-evaluate)
$(OUT)/outcomes_%.h5: $(OUT)/plans_%.h5 $(EVALUATE_BIN)
	$(STAGE_EVAL) $(EVALUATE) --plans $< --vary $(VARY) --executions $(EXECUTIONS) --out $@

$(OUT)/ablation/outcomes_%.h5: $(OUT)/ablation/plans_%.h5 $(EVALUATE_BIN)
	$(STAGE_EVAL) $(EVALUATE) --plans $< --vary $(VARY) --executions $(EXECUTIONS) --out $@

$(OUT)/conditions_%.h5: $(OUT)/plans_%.h5 $(CONDITIONS) $(EVALUATE_BIN)
	$(STAGE_EVAL) $(EVALUATE) --plans $< --conditions $(CONDITIONS) --executions $(CONDITION_EXECUTIONS) --out $@

$(CURVE_CSV): $(OUTCOMES) $(STATS_BIN)
	$(STAGE_JOB) $(STATS) curve --param $(CURVE_PARAM) --bins $(BINS) --bootstrap $(BOOTSTRAP) --seed $(SEED) --out $@ \
	  $(filter %.h5,$^)

# The ablation compares MB-EST plan sets of different N: the main one and the extra ones.
$(ABLATION_CSV): $(filter %/outcomes_mbest.h5,$(OUTCOMES)) $(ABLATION_OUTCOMES) $(STATS_BIN)
	$(STAGE_JOB) $(STATS) curve --param $(CURVE_PARAM) --bins $(BINS) --bootstrap $(BOOTSTRAP) --seed $(SEED) --out $@ \
	  $(filter %.h5,$^)

$(OUT)/table_conditions.md: $(CONDITION_OUTCOMES) $(STATS_BIN)
	$(STAGE_JOB) $(STATS) table --out $@ --csv $(OUT)/table_conditions.csv $(filter %.h5,$^)

$(HEATMAP_CSV): $(OUTCOMES) $(STATS_BIN)
	$(STAGE_JOB) $(STATS) heatmap --x $(HEATMAP_X) --y $(HEATMAP_Y) --bins $(HEATMAP_BINS) --out $@ $(filter %.h5,$^)

# Executions and tip traces in the report (rcap-render is optional: without it the report says so).
RENDER := $(BIN)/render/rcap-render
RENDER_BIN := $(wildcard $(RENDER))
REPORT_INPUTS := $(CURVE_CSV) $(ABLATION_CSV) $(TABLE_MD) $(HEATMAP_CSV) $(PLANS) $(OUTCOMES) \
  $(ABLATION_PLANS) reports/report.py reports/plan_summary.py reports/rcap_files.py $(STATS_BIN) $(RENDER_BIN)

$(OUT)/report.md: $(REPORT_INPUTS)
	$(STAGE_JOB) /usr/bin/python3 reports/report.py --out $@ --curve $(CURVE_CSV) --parameter $(CURVE_PARAM) --rcap-stats $(STATS) \
	  --plans $(PLANS) --outcomes $(OUTCOMES) --rcap-render $(RENDER) $(if $(RENDER_FPS),--render-fps $(RENDER_FPS)) \
	  $(if $(ABLATION_CSV),--ablation $(ABLATION_CSV) --ablation-plans $(ABLATION_PLANS)) \
	  $(if $(TABLE_MD),--table $(TABLE_MD)) $(if $(HEATMAP_CSV),--heatmap $(HEATMAP_CSV))
