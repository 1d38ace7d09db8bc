# The paper's synthetic evaluation (section 4.1, Figure 1) on TOSCA cat,
# centaur and horse: every non-null pose matched against the clean null pose
# of its class, clean and under every degradation and level, the kappa and tau
# sweeps of Figure 1 (a, b) on cat0--cat6, and the cross-class pairs of Figure 4.
#
#   make -f pipelines/study.mk -j2            # the whole study (see pipelines/STUDY.md)
#   make -f pipelines/study.mk -j2 QUICK=1    # the six benchmark poses only
#
# Outputs under $(STUDY_OUT) (out/study; with QUICK=1 the reports in out/study/quick):
#   results.csv, results.json   one row per run (study_table.py)
#   SUMMARY.md                  mean C per class x degradation x level, targets, plots
#   plots/*.png                 Figure 1 (a)-(d) (gnuplot, study_plots.gp) and the dense
#                               map's cumulative error curves, clean and every degradation
#                               at PICTURE_LEVEL (dense-cumulative.png, dense_cumulative.gp;
#                               not with MATCH_ARGS=DENSE=0)
#   pictures/*.png              one result picture per class and degradation
#                               (the pose with the median C at level 2), cross-class pairs
#   runs/<class>/<pose>.<deg><level>/   each run's match.mk OUT (wall_seconds, run.txt)
#   meshes/<class>/             the degraded meshes and their vertex maps
#   mesh/<class>/               shared per-mesh files (MESH_DIR): the null pose once
# Parameters as in match.mk (KAPPA=... TAU=...); a changed parameter, binary, input
# mesh or match.mk reruns the runs it affects (their sub-make then redoes only the
# stages whose command changed).

SHELL := /bin/bash
.SHELLFLAGS := -eu -o pipefail -c
.DELETE_ON_ERROR:
.SECONDARY:
.SUFFIXES:

PIPELINES := $(dir $(lastword $(MAKEFILE_LIST)))
include $(PIPELINES)params.mk

DATA ?= $(abspath $(PIPELINES)../../shared/data/tosca)
BIN ?= $(abspath $(PIPELINES)../build/bin)
MATCH := $(PIPELINES)match.mk
PFC_DEGRADE ?= $(BIN)/pfc-degrade
PFC_RENDER ?= $(BIN)/pfc-render
PYTHON ?= python3
GNUPLOT ?= gnuplot
TABLE := $(PYTHON) $(PIPELINES)study_table.py
PLOTS_GP := $(PIPELINES)study_plots.gp
DENSE_GP := $(PIPELINES)dense_cumulative.gp

# QUICK=1: one pose per class (cat6, centaur1, horse5), every degradation and level, the sweeps and the cross pairs. The runs are shared
# with the full study (a later full build reuses them); the table, plots,
# pictures and summary go to $(STUDY_OUT)/quick instead of $(STUDY_OUT).
STUDY_OUT ?= out/study
QUICK ?= 0
ifeq ($(QUICK),1)
REPORT := $(STUDY_OUT)/quick
POSES_cat := 6
POSES_centaur := 1
POSES_horse := 5
else
REPORT := $(STUDY_OUT)
POSES_cat := 1 2 3 4 5 6 7 8 9 10
POSES_centaur := 1 2 3 4 5
POSES_horse := 5 6 7 10 14 15 17
endif
CLASSES := cat centaur horse
DEGRADATIONS := noise outliers holes partial topology
LEVELS := 1 2 3
# Seed of pfc-degrade (the same for every mesh) and its extra flags.
SEED ?= 1
DEGRADE_FLAGS ?=
# Extra match.mk arguments for every run (e.g. KERNEL_FLAGS=...).
MATCH_ARGS ?=
# Figure 1 (a, b): the swept pair and values.
SWEEP_CLASS := cat
SWEEP_POSE := 6
KAPPAS ?= 0.1 0.2 0.3 0.4 0.5 0.6
TAUS ?= 0.6 0.65 0.7 0.75 0.8 0.85 0.9
# Figure 4: non-isometric pairs, pictures only (no ground truth across classes).
CROSS ?= centaur0--horse0 cat0--horse0
# The level of the per-class pictures and of Figure 1 (d).
PICTURE_LEVEL ?= 2

# Every run also depends on the programs it calls and on the match pipeline.
STAGE_BINS := $(wildcard $(addprefix $(BIN)/pfc-,smooth curvature critical persistence sample \
              features assign kernel complete dense evaluate))
MATCH_DEPS := $(MATCH) $(PIPELINES)params.mk $(STAGE_BINS)

# The parameters of this study, kept in a stamp file rewritten only when they
# change (at parse time, so `make -q` stays true when nothing changed).
PARAMS_TEXT := SMOOTH=$(SMOOTH) SMOOTH_NOISE=$(SMOOTH_NOISE) RADIUS=$(RADIUS) KAPPA=$(KAPPA) SAMPLES=$(SAMPLES) GEODESIC=$(GEODESIC) TAU=$(TAU) \
               SEED=$(SEED) DEGRADE_FLAGS=$(DEGRADE_FLAGS) DATA=$(DATA) BIN=$(BIN) MATCH_ARGS=$(MATCH_ARGS)
PARAMS := $(STUDY_OUT)/.params
$(shell mkdir -p $(STUDY_OUT) && { printf '%s\n' '$(PARAMS_TEXT)' | cmp -s - $(PARAMS) 2>/dev/null || \
        printf '%s\n' '$(PARAMS_TEXT)' > $(PARAMS); })

RUNS := $(STUDY_OUT)/runs
MESHES := $(STUDY_OUT)/meshes
MESHDIR := $(STUDY_OUT)/mesh
PLOTS := $(REPORT)/plots
PICTURES := $(REPORT)/pictures
SWEEP := $(STUDY_OUT)/sweep

# The match pipeline, run as a plain serial command (-j1, no jobserver): make
# -j2 here runs two of them at a time, and `make -q` never starts one. Stage
# parameters are passed explicitly; MATCH_ARGS adds more (KERNEL_FLAGS=...).
SUBMAKE := MAKEFLAGS= MFLAGS= $(MAKE) -s --no-print-directory -j1 -f $(MATCH) BIN=$(BIN) \
           SMOOTH=$(SMOOTH) SMOOTH_NOISE=$(SMOOTH_NOISE) RADIUS=$(RADIUS) SAMPLES=$(SAMPLES) \
           GEODESIC=$(GEODESIC) $(MATCH_ARGS)

# A timed match run (for use inside eval'd rules): $(1) = OUT dir, $(2) =
# match.mk arguments. Records the wall time in seconds in $(1)/wall_seconds
# and the epoch start and end in $(1)/wall_span, ok|failed in $(1)/status (a
# failed run is a row of the table, not the end of the study; it reruns when
# an input, a binary or a parameter changes, or after rm -r of its directory).
define timed_match
	@mkdir -p $(1)
	@s=$$$$(date +%s.%N); \
	if $(SUBMAKE) OUT=$(1) $(2) 2> $(1)/stderr.log; then echo ok > $(1)/status; \
	else echo failed > $(1)/status; echo "study: run $(1) FAILED:" >&2; tail -n 5 $(1)/stderr.log >&2; fi; \
	e=$$$$(date +%s.%N); \
	awk -v a=$$$$s -v b=$$$$e 'BEGIN { printf "%.1f\n", b - a }' > $(1)/wall_seconds; \
	printf '%s %s\n' $$$$s $$$$e > $(1)/wall_span
endef

# ---------------------------------------------------------------------------
# Null pose of each class: its per-mesh files once, in the class's MESH_DIR.
define null_rule
$(MESHDIR)/$(1)/.null.done: $(DATA)/$(1)0.off $(MATCH_DEPS) $(PARAMS)
	@mkdir -p $(MESHDIR)/$(1)
	@s=$$$$(date +%s.%N); \
	$(SUBMAKE) A=$(DATA)/$(1)0.off B=$(DATA)/$(1)0.off \
	  OUT=$(MESHDIR)/$(1) MESH_DIR=$(MESHDIR)/$(1) RENDER=0 KAPPA=$(KAPPA) TAU=$(TAU) \
	  $(MESHDIR)/$(1)/$(1)0.desc.json; \
	printf '%s %s\n' $$$$s $$$$(date +%s.%N) > $(MESHDIR)/$(1)/wall_span
	@touch $$@
endef
$(foreach c,$(CLASSES),$(eval $(call null_rule,$(c))))

# ---------------------------------------------------------------------------
# Degraded meshes: $(1) class, $(2) pose number, $(3) degradation, $(4) level.
define degrade_rule
$(MESHES)/$(1)/$(1)$(2).$(3)$(4).off $(MESHES)/$(1)/$(1)$(2).$(3)$(4).map &: \
    $(DATA)/$(1)$(2).off $(if $(filter partial,$(3)),$(DATA)/$(1)0.off) $(PFC_DEGRADE) $(PARAMS)
	@mkdir -p $(MESHES)/$(1)
	$(PFC_DEGRADE) -q -t $(3) -l $(4) -s $(SEED) $(DEGRADE_FLAGS) \
	  $(if $(filter partial,$(3)),--reference $(DATA)/$(1)0.off) \
	  --map $(MESHES)/$(1)/$(1)$(2).$(3)$(4).map -o $(MESHES)/$(1)/$(1)$(2).$(3)$(4).off $(DATA)/$(1)$(2).off
endef

# One run: $(1) class, $(2) pose number, $(3) degradation (clean|...), $(4) level (0 = clean).
# B is the (degraded) posed mesh, A the clean null pose.
run_dir = $(RUNS)/$(1)/$(1)$(2).$(if $(filter clean,$(3)),clean,$(3)$(4))
run_b = $(if $(filter clean,$(3)),$(DATA)/$(1)$(2).off,$(MESHES)/$(1)/$(1)$(2).$(3)$(4).off)
run_truth = $(if $(filter clean,$(3)),,$(MESHES)/$(1)/$(1)$(2).$(3)$(4).map)
# The mesh match.mk's stages read for mesh $(2) of class $(1): its pfc-smooth
# output in the class's MESH_DIR (a copy when it measures clean), or the mesh.
stage_mesh = $(if $(filter 0,$(strip $(SMOOTH))),$(2),$(MESHDIR)/$(1)/$(basename $(notdir $(2))).smooth.off)
define run_rule
$(call run_dir,$(1),$(2),$(3),$(4))/.done: $(call run_b,$(1),$(2),$(3),$(4)) $(call run_truth,$(1),$(2),$(3),$(4)) \
    $(DATA)/$(1)0.off $(DATA)/$(1).sym.txt $(MESHDIR)/$(1)/.null.done $(MATCH_DEPS) $(PARAMS)
	$(call timed_match,$(call run_dir,$(1),$(2),$(3),$(4)),A=$(DATA)/$(1)0.off B=$(call run_b,$(1),$(2),$(3),$(4)) \
	  MESH_DIR=$(MESHDIR)/$(1) SYM=$(DATA)/$(1).sym.txt $(if $(call run_truth,$(1),$(2),$(3),$(4)),TRUTH=$(call run_truth,$(1),$(2),$(3),$(4))) \
	  RENDER=0 KAPPA=$(KAPPA) TAU=$(TAU))
	@printf '%s\n' class=$(1) pose=$(1)$(2) degradation=$(3) level=$(4) kappa=$(KAPPA) tau=$(TAU) \
	  R=$(SAMPLES) a=$(DATA)/$(1)0.off b=$(call run_b,$(1),$(2),$(3),$(4)) \
	  mesh_a=$(call stage_mesh,$(1),$(DATA)/$(1)0.off) mesh_b=$(call stage_mesh,$(1),$(call run_b,$(1),$(2),$(3),$(4))) \
	  > $(call run_dir,$(1),$(2),$(3),$(4))/run.txt
	@touch $$@
endef

ALL_RUNS :=
define class_runs
$(foreach p,$(POSES_$(1)),\
  $(eval $(call run_rule,$(1),$(p),clean,0))\
  $(eval ALL_RUNS += $(call run_dir,$(1),$(p),clean,0))\
  $(foreach d,$(DEGRADATIONS),$(foreach l,$(LEVELS),\
    $(eval $(call degrade_rule,$(1),$(p),$(d),$(l)))\
    $(eval $(call run_rule,$(1),$(p),$(d),$(l)))\
    $(eval ALL_RUNS += $(call run_dir,$(1),$(p),$(d),$(l))))))
endef
$(foreach c,$(CLASSES),$(eval $(call class_runs,$(c))))
RUN_DONE := $(addsuffix /.done,$(ALL_RUNS))

# ---------------------------------------------------------------------------
# Figure 1 (a, b): cat0 vs cat6 clean, one parameter swept. A kappa value
# changes the per-mesh features, so each has its own MESH_DIR (its OUT); a tau
# value only changes the pair stages, so the tau runs share the class MESH_DIR
# after the clean run of the same pair has filled it.
SW_A := $(DATA)/$(SWEEP_CLASS)0.off
SW_B := $(DATA)/$(SWEEP_CLASS)$(SWEEP_POSE).off
SW_SYM := $(DATA)/$(SWEEP_CLASS).sym.txt
define kappa_rule
$(SWEEP)/kappa-$(1)/.done: $(SW_A) $(SW_B) $(SW_SYM) $(MATCH_DEPS) $(PARAMS)
	$(call timed_match,$(SWEEP)/kappa-$(1),A=$(SW_A) B=$(SW_B) SYM=$(SW_SYM) RENDER=0 KAPPA=$(1) TAU=$(TAU))
	@printf '%s\n' kappa=$(1) tau=$(TAU) R=$(SAMPLES) > $(SWEEP)/kappa-$(1)/run.txt
	@touch $$@
endef
define tau_rule
$(SWEEP)/tau-$(1)/.done: $(call run_dir,$(SWEEP_CLASS),$(SWEEP_POSE),clean,0)/.done $(SW_A) $(SW_B) $(SW_SYM) $(MATCH_DEPS) $(PARAMS)
	$(call timed_match,$(SWEEP)/tau-$(1),A=$(SW_A) B=$(SW_B) SYM=$(SW_SYM) MESH_DIR=$(MESHDIR)/$(SWEEP_CLASS) RENDER=0 KAPPA=$(KAPPA) TAU=$(1))
	@printf '%s\n' kappa=$(KAPPA) tau=$(1) R=$(SAMPLES) > $(SWEEP)/tau-$(1)/run.txt
	@touch $$@
endef
$(foreach k,$(KAPPAS),$(eval $(call kappa_rule,$(k))))
$(foreach t,$(TAUS),$(eval $(call tau_rule,$(t))))
KAPPA_DIRS := $(addprefix $(SWEEP)/kappa-,$(KAPPAS))
TAU_DIRS := $(addprefix $(SWEEP)/tau-,$(TAUS))

# ---------------------------------------------------------------------------
# Figure 4: cross-class pairs, pictures only (each in its own MESH_DIR).
define cross_rule
$(STUDY_OUT)/cross/$(1)/.done: $(DATA)/$(firstword $(subst --, ,$(1))).off $(DATA)/$(lastword $(subst --, ,$(1))).off \
    $(MATCH_DEPS) $(PFC_RENDER) $(PARAMS)
	$(call timed_match,$(STUDY_OUT)/cross/$(1),A=$(DATA)/$(firstword $(subst --, ,$(1))).off \
	  B=$(DATA)/$(lastword $(subst --, ,$(1))).off RENDER=1 KAPPA=$(KAPPA) TAU=$(TAU))
	@touch $$@
$(PICTURES)/cross-$(1).png: $(STUDY_OUT)/cross/$(1)/.done
	@mkdir -p $(PICTURES)
	cp $(STUDY_OUT)/cross/$(1)/correspondences.png $$@
endef
$(foreach x,$(CROSS),$(eval $(call cross_rule,$(x))))
CROSS_PNG := $(foreach x,$(CROSS),$(PICTURES)/cross-$(x).png)

# ---------------------------------------------------------------------------
# One picture per class and degradation: the pose with the median C at
# PICTURE_LEVEL (clean: among the clean runs).
define picture_rule
$(PICTURES)/$(1)-$(2).png: $(foreach p,$(POSES_$(1)),$(call run_dir,$(1),$(p),$(2),$(PICTURE_LEVEL))/.done) $(PFC_RENDER)
	@mkdir -p $(PICTURES)
	d=$$$$($(TABLE) median $(foreach p,$(POSES_$(1)),$(call run_dir,$(1),$(p),$(2),$(PICTURE_LEVEL)))); \
	a=$$$$(sed -n 's/^mesh_a=//p' $$$$d/run.txt); b=$$$$(sed -n 's/^mesh_b=//p' $$$$d/run.txt); \
	$(PFC_RENDER) -q matches --mesh-a $$$$a --mesh-b $$$$b $$$$d/correspondences.json \
	  --evaluation $$$$d/evaluation.json -o $$@; \
	echo "$$@: $$$$d" > $$@.source
endef
$(foreach c,$(CLASSES),$(foreach d,clean $(DEGRADATIONS),$(eval $(call picture_rule,$(c),$(d)))))
PICTURE_PNG := $(foreach c,$(CLASSES),$(foreach d,clean $(DEGRADATIONS),$(PICTURES)/$(c)-$(d).png))

# ---------------------------------------------------------------------------
# The table, the plot data, the plots and the summary.
TABLE_OUT := $(REPORT)/results.csv $(REPORT)/results.json $(PLOTS)/kappa.dat $(PLOTS)/tau.dat \
             $(PLOTS)/mean_c.dat $(foreach c,$(CLASSES),$(PLOTS)/pairs-$(c).dat) $(PLOTS)/cumulative.dat
$(TABLE_OUT) &: $(RUN_DONE) $(addsuffix /.done,$(KAPPA_DIRS) $(TAU_DIRS)) $(PIPELINES)study_table.py
	@mkdir -p $(PLOTS)
	$(TABLE) table --out $(REPORT) --plots $(PLOTS) --level $(PICTURE_LEVEL) \
	  --kappa-dirs $(KAPPA_DIRS) --tau-dirs $(TAU_DIRS) --runs $(ALL_RUNS)

FIG_PNG := $(PLOTS)/fig1a-kappa.png $(PLOTS)/fig1b-tau.png $(PLOTS)/fig1c-mean-c.png \
           $(foreach c,$(CLASSES),$(PLOTS)/fig1d-$(c).png)
$(FIG_PNG) &: $(TABLE_OUT) $(PLOTS_GP)
	$(GNUPLOT) -e "dir='$(PLOTS)'; classes='$(CLASSES)'; level='$(PICTURE_LEVEL)'" $(PLOTS_GP)
# The dense map's curves (the runs have map.json unless MATCH_ARGS holds DENSE=0).
DENSE_PNG := $(if $(findstring DENSE=0,$(MATCH_ARGS)),,$(PLOTS)/dense-cumulative.png)
$(PLOTS)/dense-cumulative.png: $(TABLE_OUT) $(DENSE_GP)
	$(GNUPLOT) -e "data='$(PLOTS)/cumulative.dat'; out='$@'; name='mean per degradation, level $(PICTURE_LEVEL)'; mode='series'" $(DENSE_GP)
PLOT_PNG := $(FIG_PNG) $(DENSE_PNG)

$(REPORT)/SUMMARY.md: $(TABLE_OUT) $(PLOT_PNG) $(PICTURE_PNG) $(CROSS_PNG) $(PIPELINES)study_table.py
	$(TABLE) summary --out $(REPORT) --params $(PARAMS) --plots $(PLOT_PNG) --pictures $(PICTURE_PNG) $(CROSS_PNG) \
	  --spans $(addsuffix /wall_span,$(ALL_RUNS) $(KAPPA_DIRS) $(TAU_DIRS) \
	     $(addprefix $(STUDY_OUT)/cross/,$(CROSS)) $(addprefix $(MESHDIR)/,$(CLASSES)))

.DEFAULT_GOAL := all
.PHONY: all runs table plots pictures
all: $(REPORT)/SUMMARY.md
runs: $(RUN_DONE)
table: $(TABLE_OUT)
plots: $(PLOT_PNG)
pictures: $(PICTURE_PNG) $(CROSS_PNG)
