# The TOSCA benchmark: every pose of cat, centaur and horse matched against
# the null pose of its class (the paper's protocol), one parameter set.
#
#   make -f pipelines/tosca.mk table      # the six benchmark pairs, a table
#   make -f pipelines/tosca.mk all-table  # all 22 pairs, a table
#
# Parameters as in match.mk (KAPPA=..., TAU=...); results in $(TOSCA_OUT)/<a>--<b>/.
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

.PHONY: table all-table FORCE
table: $(foreach p,$(SIX),$(TOSCA_OUT)/$(p)/.done)
	@python3 $(PIPELINES)table.py $(addprefix $(TOSCA_OUT)/,$(SIX))
all-table: $(foreach p,$(ALL),$(TOSCA_OUT)/$(p)/.done)
	@python3 $(PIPELINES)table.py $(addprefix $(TOSCA_OUT)/,$(ALL))

# Each pair runs the match pipeline (which does nothing when up to date) and
# records its wall time when it did work.
$(TOSCA_OUT)/%/.done: FORCE
	@mkdir -p $(TOSCA_OUT)/$*
	@start=$$(date +%s.%N); \
	if ! $(MAKE) -s -q -f $(PIPELINES)match.mk A=$(DATA)/$(call a_of,$*).off B=$(DATA)/$(call b_of,$*).off \
	     SYM=$(DATA)/$(call class_of,$*).sym.txt OUT=$(TOSCA_OUT)/$* 2>/dev/null; then \
	  $(MAKE) -s -f $(PIPELINES)match.mk A=$(DATA)/$(call a_of,$*).off B=$(DATA)/$(call b_of,$*).off \
	     SYM=$(DATA)/$(call class_of,$*).sym.txt OUT=$(TOSCA_OUT)/$* -j2; \
	  end=$$(date +%s.%N); awk -v a=$$start -v b=$$end 'BEGIN { printf "%.1f\n", b - a }' > $(TOSCA_OUT)/$*/wall_seconds; \
	fi; touch $@
