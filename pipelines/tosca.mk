# The TOSCA benchmark: every pose of cat, centaur and horse matched against
# the null pose of its class (the paper's protocol), one parameter set.
#
#   make -f pipelines/tosca.mk table      # the six benchmark pairs, a table
#   make -f pipelines/tosca.mk all-table  # all 22 pairs, a table
#
# Parameters as in match.mk (KAPPA=..., TAU=...); results in $(TOSCA_OUT)/<a>--<b>/.
# With the dense map (match.mk's DENSE, on by default) every table gains the
# dense columns and writes the dense cumulative error curves of its pairs to
# $(TOSCA_OUT)/cumulative-<table>.dat and, with gnuplot, .png.
SHELL := /bin/bash
.SHELLFLAGS := -eu -o pipefail -c
PIPELINES := $(dir $(lastword $(MAKEFILE_LIST)))
DATA ?= $(abspath $(PIPELINES)../../shared/data/tosca)
TOSCA_OUT ?= out/tosca

SIX := cat0--cat6 cat0--cat2 centaur0--centaur1 centaur0--centaur4 horse0--horse5 horse0--horse14
ALL := $(foreach k,1 2 3 4 5 6 7 8 9 10,cat0--cat$(k)) \
       $(foreach k,1 2 3 4 5,centaur0--centaur$(k)) \
       $(foreach k,5 6 7 10 14 15 17,horse0--horse$(k))

a_of = $(firstword $(subst --, ,$(1)))
b_of = $(lastword $(subst --, ,$(1)))
class_of = $(patsubst %0,%,$(call a_of,$(1)))

GNUPLOT ?= gnuplot
# The table of pairs $(2) (OUT dirs) named $(1), with the cumulative curves.
define print_table
@python3 $(PIPELINES)table.py --cumulative $(TOSCA_OUT)/cumulative-$(1).dat $(2)
@if command -v $(GNUPLOT) > /dev/null && [ $$(head -n 1 $(TOSCA_OUT)/cumulative-$(1).dat | wc -w) -gt 2 ]; then \
  $(GNUPLOT) -e "data='$(TOSCA_OUT)/cumulative-$(1).dat'; out='$(TOSCA_OUT)/cumulative-$(1).png'; name='$(1)'" \
    $(PIPELINES)dense_cumulative.gp; fi
endef

.PHONY: table all-table FORCE
table: $(foreach p,$(SIX),$(TOSCA_OUT)/$(p)/.done)
	$(call print_table,table,$(addprefix $(TOSCA_OUT)/,$(SIX)))
all-table: $(foreach p,$(ALL),$(TOSCA_OUT)/$(p)/.done)
	$(call print_table,all-table,$(addprefix $(TOSCA_OUT)/,$(ALL)))

# Independently meshed surfaces (../shared/data/tosca_5k: every pose remeshed on
# its own to about 5,000 vertices), the same 22 pairs three ways:
#   make -f pipelines/tosca.mk remeshed-table   # both remeshed
#   make -f pipelines/tosca.mk mixed-table      # full-resolution A, remeshed B
#   make -f pipelines/tosca.mk mixed-rev-table  # remeshed A, full-resolution B
# The last one's truth (full-resolution vertex -> remeshed null-pose vertex) is
# derived here by nearest vertices (nearest_truth.py), once per class.
DATA5K ?= $(abspath $(DATA)/../tosca_5k)
.PHONY: remeshed-table mixed-table mixed-rev-table
remeshed-table: $(foreach p,$(ALL),$(TOSCA_OUT)/5k/$(p)/.done)
	$(call print_table,remeshed-table,$(addprefix $(TOSCA_OUT)/5k/,$(ALL)))
mixed-table: $(foreach p,$(ALL),$(TOSCA_OUT)/full-5k/$(p)/.done)
	$(call print_table,mixed-table,$(addprefix $(TOSCA_OUT)/full-5k/,$(ALL)))
mixed-rev-table: $(foreach p,$(ALL),$(TOSCA_OUT)/5k-full/$(p)/.done)
	$(call print_table,mixed-rev-table,$(addprefix $(TOSCA_OUT)/5k-full/,$(ALL)))

TRUTH_5K_FULL := $(foreach c,cat centaur horse,$(TOSCA_OUT)/truth/$(c)0-5k.txt)
$(TRUTH_5K_FULL): $(TOSCA_OUT)/truth/%0-5k.txt: $(DATA)/%0.off $(DATA5K)/%0.off $(PIPELINES)nearest_truth.py
	@mkdir -p $(@D)
	python3 $(PIPELINES)nearest_truth.py $(DATA)/$*0.off $(DATA5K)/$*0.off > $@.tmp && mv $@.tmp $@

# Each pair runs the match pipeline (which does nothing when up to date) and
# records its wall time when it did work: $(1) = OUT, then match.mk's arguments.
define run_pair
@mkdir -p $(1)
@start=$$(date +%s.%N); \
if ! $(MAKE) -s -q -f $(PIPELINES)match.mk $(2) OUT=$(1) 2>/dev/null; then \
  $(MAKE) -s -f $(PIPELINES)match.mk $(2) OUT=$(1) -j2; \
  end=$$(date +%s.%N); awk -v a=$$start -v b=$$end 'BEGIN { printf "%.1f\n", b - a }' > $(1)/wall_seconds; \
fi; touch $(1)/.done
endef

$(TOSCA_OUT)/5k/%/.done: FORCE
	$(call run_pair,$(TOSCA_OUT)/5k/$*,A=$(DATA5K)/$(call a_of,$*).off B=$(DATA5K)/$(call b_of,$*).off \
	  TRUTH=$(DATA5K)/$(call b_of,$*).truth.txt SYM=$(DATA5K)/$(call class_of,$*)0.sym.txt)
$(TOSCA_OUT)/full-5k/%/.done: FORCE
	$(call run_pair,$(TOSCA_OUT)/full-5k/$*,A=$(DATA)/$(call a_of,$*).off B=$(DATA5K)/$(call b_of,$*).off \
	  TRUTH=$(DATA5K)/$(call b_of,$*).truth-full.txt SYM=$(DATA)/$(call class_of,$*).sym.txt)
$(TOSCA_OUT)/5k-full/%/.done: FORCE | $(TRUTH_5K_FULL)
	$(call run_pair,$(TOSCA_OUT)/5k-full/$*,A=$(DATA5K)/$(call a_of,$*).off B=$(DATA)/$(call b_of,$*).off \
	  TRUTH=$(TOSCA_OUT)/truth/$(call class_of,$*)0-5k.txt SYM=$(DATA5K)/$(call class_of,$*)0.sym.txt)

# The full-resolution pairs (one triangulation).
$(TOSCA_OUT)/%/.done: FORCE
	$(call run_pair,$(TOSCA_OUT)/$*,A=$(DATA)/$(call a_of,$*).off B=$(DATA)/$(call b_of,$*).off \
	  SYM=$(DATA)/$(call class_of,$*).sym.txt)
