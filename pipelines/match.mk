# Two meshes in, their corresponding feature points out.
#
#   make -f pipelines/match.mk A=cat0.off B=cat6.off OUT=out/cat0--cat6 \
#        [SYM=cat.sym.txt] [TRUTH=map.txt] [KAPPA=...] [TAU=...] [-j2]
#
# Every intermediate file stays in $(OUT) for inspection (pfc-info FILE):
#   <name>.smooth.off   the mesh every later stage reads (pfc-smooth): smoothed
#                       when it measures as noisy, else a copy (SMOOTH=0: no
#                       such file, the stages read the input)
#   <name>.curv.ply     curvature (pfc-curvature)
#   <name>.crit.json    critical cells (pfc-critical)
#   <name>.pers.json    persistence pairs and feature points X (pfc-persistence)
#   <name>.samples.json farthest-point samples Y (pfc-sample)
#   <name>.desc.json    feature vectors and feature geodesics (pfc-features)
#   sigma1.json         Hungarian assignment (pfc-assign)
#   sigma2.json         consistent kernel (pfc-kernel)
#   sigma3.json         completed correspondences Σ3 (pfc-complete), with the
#                       dense map; without it (DENSE=0 or PAIR=0) they are
#                       correspondences.json
#   map.json            dense map, every vertex of A to B and back (pfc-dense;
#                       DENSE=0 skips it)
#   correspondences.json  final correspondences: Σ3, less the pairs the dense map
#                       contradicts (it was made without them), plus the features
#                       the map pairs (pfc-pair; PAIR=0 skips it). When pfc-dense
#                       refuses (fewer than 4 pairs in Σ3) the run fails there
#                       and Σ3 is in sigma3.json
#   correspondences.png the picture (pfc-render; RENDER=0 skips it)
#   transfer.png        the dense map's picture: A in a pattern of its own, B
#                       coloured through the map (pfc-render transfer; with
#                       the dense map and RENDER=1)
#   evaluation.json     correspondence error C and counts (pfc-evaluate), when
#                       ground truth is given (SYM or TRUTH) or EVALUATE=1;
#                       measured on mesh a as the stages saw it (<a>.smooth.off);
#                       with the dense map also its "dense" block (--map)
# Swap any stage for another command: PFC_KERNEL=./my-kernel, and add flags
# with KERNEL_FLAGS=...; the same holds for every stage.

SHELL := /bin/bash
.SHELLFLAGS := -eu -o pipefail -c
.DELETE_ON_ERROR:
.SECONDARY:
.SUFFIXES:

PIPELINES := $(dir $(lastword $(MAKEFILE_LIST)))
include $(PIPELINES)params.mk

# glibc's malloc backs the stages' big arrays with transparent huge pages
# (fewer page faults and TLB misses: reading a 1.8M-vertex mesh takes a third
# less CPU). Set GLIBC_TUNABLES yourself to override.
export GLIBC_TUNABLES ?= glibc.malloc.hugetlb=1

ifndef A
$(error give the first mesh: A=<mesh>)
endif
ifndef B
$(error give the second mesh: B=<mesh>)
endif
OUT ?= out/match
# Where the per-mesh files (curvature ... descriptors) go: $(OUT) by default;
# a shared directory lets many pairs reuse one mesh's files (the mesh's file
# name is its stem there, so give distinct meshes distinct names).
MESH_DIR ?= $(OUT)

BIN ?= $(abspath $(PIPELINES)../build/bin)
PFC_SMOOTH ?= $(BIN)/pfc-smooth
PFC_CURVATURE ?= $(BIN)/pfc-curvature
PFC_CRITICAL ?= $(BIN)/pfc-critical
PFC_PERSISTENCE ?= $(BIN)/pfc-persistence
PFC_SAMPLE ?= $(BIN)/pfc-sample
PFC_FEATURES ?= $(BIN)/pfc-features
PFC_ASSIGN ?= $(BIN)/pfc-assign
PFC_KERNEL ?= $(BIN)/pfc-kernel
PFC_COMPLETE ?= $(BIN)/pfc-complete
PFC_DENSE ?= $(BIN)/pfc-dense
PFC_PAIR ?= $(BIN)/pfc-pair
PFC_EVALUATE ?= $(BIN)/pfc-evaluate
PFC_RENDER ?= $(BIN)/pfc-render
# RENDER=0 skips the picture of the result.
RENDER ?= 1
# DENSE=0 skips the dense map (and pfc-pair); PAIR=0 only pfc-pair.
DENSE ?= 1
PAIR ?= 1

SMOOTH_FLAGS ?=
CURVATURE_FLAGS ?=
CRITICAL_FLAGS ?=
PERSISTENCE_FLAGS ?=
SAMPLE_FLAGS ?=
FEATURES_FLAGS ?=
ASSIGN_FLAGS ?=
KERNEL_FLAGS ?=
COMPLETE_FLAGS ?=
DENSE_FLAGS ?=
PAIR_FLAGS ?=
EVALUATE_FLAGS ?=
RENDER_FLAGS ?=

# Every recipe below is one simple command (no pipe, no list). While every
# stage is pfc's own (no PFC_<STAGE> or <STAGE>_FLAGS given), make runs the
# recipes without a shell, saving a bash start (~6 ms) per stage; a swapped
# stage or added flags may want bash's -eu -o pipefail, so then every recipe
# runs through bash as above.
STAGE_VARS := SMOOTH CURVATURE CRITICAL PERSISTENCE SAMPLE FEATURES ASSIGN KERNEL COMPLETE DENSE PAIR EVALUATE RENDER
GIVEN_STAGE_VARS := $(filter-out file undefined,$(foreach s,$(STAGE_VARS),$(origin PFC_$(s)) $(origin $(s)_FLAGS)))
ifeq ($(GIVEN_STAGE_VARS),)
SHELL := /bin/sh
.SHELLFLAGS := -c
endif

NAME_A := $(basename $(notdir $(A)))
NAME_B := $(basename $(notdir $(B)))
ifeq ($(NAME_A),$(NAME_B))
NAME_B := $(NAME_B)-b
endif

# The full command of each stage; its stamp file changes only when it does.
CMD_smooth      = $(PFC_SMOOTH) -q --iterations $(SMOOTH) --min-noise $(SMOOTH_NOISE) $(SMOOTH_FLAGS)
CMD_curvature   = $(PFC_CURVATURE) -q --radius $(RADIUS) $(CURVATURE_FLAGS)
CMD_critical    = $(PFC_CRITICAL) -q $(CRITICAL_FLAGS)
CMD_persistence = $(PFC_PERSISTENCE) -q --kappa $(KAPPA) $(PERSISTENCE_FLAGS)
CMD_sample      = $(PFC_SAMPLE) -q --count $(SAMPLES) --geodesic $(GEODESIC) $(SAMPLE_FLAGS)
CMD_features    = $(PFC_FEATURES) -q --geodesic $(GEODESIC) $(FEATURES_FLAGS)
CMD_assign      = $(PFC_ASSIGN) -q $(ASSIGN_FLAGS)
CMD_kernel      = $(PFC_KERNEL) -q --tau $(TAU) $(KERNEL_FLAGS)
CMD_complete    = $(PFC_COMPLETE) -q --tau $(TAU) $(COMPLETE_FLAGS)
CMD_dense       = $(PFC_DENSE) -q --k-end $(DENSE_K) --coarse-vertices $(DENSE_COARSE) $(DENSE_FLAGS)
CMD_pair        = $(PFC_PAIR) -q --radius $(PAIR_RADIUS) $(PAIR_FLAGS)
CMD_render      = $(PFC_RENDER) -q matches $(RENDER_FLAGS)
CMD_transfer    = $(PFC_RENDER) -q transfer $(RENDER_FLAGS)
CMD_evaluate    = $(PFC_EVALUATE) --geodesic $(GEODESIC) $(EVALUATE_FLAGS) \
                  $(if $(TRUTH),--truth $(TRUTH)) $(if $(SYM),--sym $(SYM))
STAGES := smooth curvature critical persistence sample features assign kernel complete dense pair evaluate render transfer
CMD := $(OUT)/.cmd
MCMD := $(MESH_DIR)/.cmd

HAS_TRUTH := $(if $(SYM)$(TRUTH)$(EVALUATE),1)
# pfc-complete's Σ3 is the final result unless pfc-pair extends it.
WITH_PAIR := $(and $(filter 1,$(DENSE)),$(filter 1,$(PAIR)))
SIGMA3 := $(OUT)/$(if $(WITH_PAIR),sigma3.json,correspondences.json)
all: $(OUT)/correspondences.json $(if $(filter 1,$(DENSE)),$(OUT)/map.json) $(if $(HAS_TRUTH),$(OUT)/evaluation.json) \
     $(if $(filter 1,$(RENDER)),$(OUT)/correspondences.png) \
     $(if $(and $(filter 1,$(DENSE)),$(filter 1,$(RENDER))),$(OUT)/transfer.png)
.PHONY: all

$(sort $(OUT) $(MESH_DIR) $(CMD) $(MCMD)):
	mkdir -p $@

# A rule also depends on its program, so a rebuilt stage reruns.
tool = $(wildcard $(firstword $(PFC_$(1))))

# Stamps are brought up to date while the Makefile is read (so `make -q`
# tells the truth): a stamp is rewritten only when its command changed.
# Their directories are made first, by one shell and only when missing (a
# shell per stamp cost ~10 ms each, in series, before any stage started).
STAMP_DIRS := $(sort $(CMD) $(MCMD))
ifneq ($(words $(wildcard $(addsuffix /.,$(STAMP_DIRS)))),$(words $(STAMP_DIRS)))
$(shell mkdir -p $(STAMP_DIRS))
endif
define refresh_stamp
ifneq ($$(file <$(1)),$$($(2)))
$$(file >$(1),$$($(2)))
endif
endef
$(foreach s,$(STAGES),$(eval $(call refresh_stamp,$(CMD)/$(s),CMD_$(s))))
ifneq ($(MCMD),$(CMD))
$(foreach s,smooth curvature critical persistence sample features,$(eval $(call refresh_stamp,$(MCMD)/$(s),CMD_$(s))))
endif

# The per-mesh chain, for side $(1) = name, $(2) = mesh file.
define mesh_chain
$(MESH_DIR)/$(1).curv.ply: $(2) $(MCMD)/curvature $(call tool,CURVATURE) | $(MESH_DIR)
	$(CMD_curvature) $(2) -o $$@
$(MESH_DIR)/$(1).crit.json: $(MESH_DIR)/$(1).curv.ply $(MCMD)/critical $(call tool,CRITICAL)
	$(CMD_critical) $$< -o $$@
$(MESH_DIR)/$(1).pers.json: $(MESH_DIR)/$(1).crit.json $(MCMD)/persistence $(call tool,PERSISTENCE)
	$(CMD_persistence) $$< -o $$@
$(MESH_DIR)/$(1).samples.json: $(2) $(MCMD)/sample $(call tool,SAMPLE) | $(MESH_DIR)
	$(CMD_sample) $(2) -o $$@
$(MESH_DIR)/$(1).desc.json: $(MESH_DIR)/$(1).pers.json $(MESH_DIR)/$(1).samples.json $(2) $(MCMD)/features $(call tool,FEATURES)
	$(CMD_features) $$< --mesh $(2) --samples $(MESH_DIR)/$(1).samples.json -o $$@
endef

# The mesh the stages read: the input through pfc-smooth, or (SMOOTH=0) the input.
ifeq ($(strip $(SMOOTH)),0)
MESH_A := $(A)
MESH_B := $(B)
else
MESH_A := $(MESH_DIR)/$(NAME_A).smooth.off
MESH_B := $(MESH_DIR)/$(NAME_B).smooth.off
define smooth_rule
$(MESH_DIR)/$(1).smooth.off: $(2) $(MCMD)/smooth $(call tool,SMOOTH) | $(MESH_DIR)
	$(CMD_smooth) $(2) -o $$@
endef
$(eval $(call smooth_rule,$(NAME_A),$(A)))
$(eval $(call smooth_rule,$(NAME_B),$(B)))
endif
$(eval $(call mesh_chain,$(NAME_A),$(MESH_A)))
$(eval $(call mesh_chain,$(NAME_B),$(MESH_B)))

$(OUT)/sigma1.json: $(MESH_DIR)/$(NAME_A).desc.json $(MESH_DIR)/$(NAME_B).desc.json $(CMD)/assign $(call tool,ASSIGN) | $(OUT)
	$(CMD_assign) $(MESH_DIR)/$(NAME_A).desc.json $(MESH_DIR)/$(NAME_B).desc.json -o $@
$(OUT)/sigma2.json: $(OUT)/sigma1.json $(CMD)/kernel $(call tool,KERNEL)
	$(CMD_kernel) $< -o $@
$(SIGMA3): $(OUT)/sigma2.json $(CMD)/complete $(call tool,COMPLETE)
	$(CMD_complete) $< -o $@
# The dense map from Σ3 on the meshes the stages read.
$(OUT)/map.json: $(SIGMA3) $(MESH_A) $(MESH_B) $(CMD)/dense $(call tool,DENSE)
	$(CMD_dense) $< --mesh-a $(MESH_A) --mesh-b $(MESH_B) -o $@
ifneq ($(WITH_PAIR),)
# Σ3 plus the features its dense map pairs.
$(OUT)/correspondences.json: $(SIGMA3) $(OUT)/map.json $(MESH_A) $(MESH_B) $(CMD)/pair $(call tool,PAIR)
	$(CMD_pair) $< --map $(OUT)/map.json --mesh-a $(MESH_A) --mesh-b $(MESH_B) -o $@
endif
# With the dense map, its evaluation too (tearing measured on mesh b).
$(OUT)/evaluation.json: $(OUT)/correspondences.json $(MESH_A) $(CMD)/evaluate $(call tool,EVALUATE) $(TRUTH) $(SYM) \
                        $(if $(filter 1,$(DENSE)),$(OUT)/map.json $(MESH_B))
	$(CMD_evaluate) $< --mesh-a $(MESH_A) $(if $(filter 1,$(DENSE)),--map $(OUT)/map.json --mesh-b $(MESH_B)) -o $@

# The picture: both meshes side by side, each pair in its colour and joined by
# a line (green/orange/red by correct/symmetric/mismatch with ground truth).
$(OUT)/correspondences.png: $(OUT)/correspondences.json $(MESH_A) $(MESH_B) $(CMD)/render $(call tool,RENDER) \
                            $(if $(HAS_TRUTH),$(OUT)/evaluation.json)
	$(CMD_render) --mesh-a $(MESH_A) --mesh-b $(MESH_B) $< $(if $(HAS_TRUTH),--evaluation $(OUT)/evaluation.json) -o $@

# The dense map's picture: A in its position/checker pattern, B coloured through b_to_a.
$(OUT)/transfer.png: $(OUT)/map.json $(MESH_A) $(MESH_B) $(CMD)/transfer $(call tool,RENDER)
	$(CMD_transfer) $< --mesh-a $(MESH_A) --mesh-b $(MESH_B) -o $@
