# The demo: a generated "creature" in two poses (pose 0 straight, pose 2 bent
# by 50 degrees; same vertex ids, so the ground truth is the identity)
# matched end to end. Results in out/demo/.
SHELL := /bin/bash
.SHELLFLAGS := -eu -o pipefail -c
.DELETE_ON_ERROR:
PIPELINES := $(dir $(lastword $(MAKEFILE_LIST)))
BIN ?= $(abspath $(PIPELINES)../build/bin)
DEMO ?= out/demo

all: $(DEMO)/creature0.off $(DEMO)/creature2.off
	$(MAKE) -f $(PIPELINES)match.mk A=$(DEMO)/creature0.off B=$(DEMO)/creature2.off OUT=$(DEMO) EVALUATE=1
	@$(BIN)/pfc-info $(DEMO)/evaluation.json | grep -E "^(C|n_correspondences|n_correct|n_symmetric|n_mismatch|geodesic_diameter):"
	@echo "demo: every intermediate file is in $(DEMO)/ (pfc-info FILE); the picture: $(DEMO)/correspondences.png"
.PHONY: all

$(DEMO)/creature%.off:
	mkdir -p $(DEMO)
	$(BIN)/pfc-shape creature --subdivisions 5 --pose $* -o $@
