# rcap suite: the study pipeline (study.mk) for several benchmarks, and an index report over them.
#
#   make -f pipelines/suite.mk PRESET=paper                       # all four benchmarks, out/paper/
#   make -f pipelines/suite.mk PRESET=demo SCENARIOS="peg elastic" OUT=out/suite
#
# Each scenario's study runs in OUT/SCENARIO with the preset's scale and the scenario's own settings
# (pipelines/scenarios/SCENARIO.mk); OUT/index.md summarises them all and links their reports.
.DELETE_ON_ERROR:
.SUFFIXES:
SHELL := /bin/bash

PRESET ?= paper
SCENARIOS ?= peg gear puzzle elastic
BIN ?= build/release
OUT ?= out/$(PRESET)
REPORTS := $(foreach s,$(SCENARIOS),$(OUT)/$(s)/report.md)

.PHONY: all $(REPORTS)
all: $(OUT)/index.md

# Always delegated: study.mk knows what in a scenario's study is up to date.
$(REPORTS): $(OUT)/%/report.md:
	$(MAKE) --no-print-directory -f pipelines/study.mk PRESET=$(PRESET) SCENARIO=$* OUT=$(OUT)/$* BIN=$(BIN)

$(OUT)/index.md: $(REPORTS) reports/suite_index.py reports/rcap_files.py
	/usr/bin/python3 reports/suite_index.py --out $@ --rcap-stats $(BIN)/stats/rcap-stats $(foreach s,$(SCENARIOS),$(OUT)/$(s))
