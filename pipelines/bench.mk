# Speed and memory, measured (pipelines/benchmark.py prints the figures).
#
#   make -f pipelines/bench.mk benchmark   # cat0--cat6 and centaur0--centaur1: every stage,
#                                          # single thread and on all cores, peak memory,
#                                          # the whole match, ratio to the paper (RUNS=3)
#   make -f pipelines/bench.mk scaling     # cat0--cat6 at ~5k, 28k, 110k, 450k, 1.8M vertices
#                                          # (pfc-remesh): time, memory, growth exponent, C
#
#   make -f pipelines/bench.mk scaling SIZES=loop3 HUGEPAGES=1
#                                          # the 1.8M pair only, every process with malloc on
#                                          # transparent huge pages (GLIBC_TUNABLES=glibc.malloc.hugetlb=1)
#
# Results: $(BENCH_OUT)/benchmark.md|json, $(BENCH_OUT)/scaling/scaling.md|json.
# Run it on an otherwise idle machine: it times whole processes by the wall clock.
PIPELINES := $(dir $(lastword $(MAKEFILE_LIST)))
BIN ?= $(abspath $(PIPELINES)../build/bin)
DATA ?= $(abspath $(PIPELINES)../../shared/data/tosca)
BENCH_OUT ?= out/bench
RUNS ?= 3
PAIRS ?= cat0--cat6 centaur0--centaur1
SCALING_PAIR ?= cat0--cat6
SIZES ?= dec5000 orig loop1 loop2 loop3
# HUGEPAGES=1 (the default, as match.mk does): glibc's transparent-huge-page
# malloc for every command (measured at 1.8M vertices: pfc-critical 0.61x,
# pfc-sample 0.72x the CPU time); HUGEPAGES=0 measures without, whole match too.
HUGEPAGES ?= 1
BENCH := python3 $(PIPELINES)benchmark.py --bin $(BIN) --data $(DATA) --out $(BENCH_OUT) --runs $(RUNS) \
         $(if $(filter 1,$(HUGEPAGES)),--hugepages)

.PHONY: benchmark scaling
benchmark:
	$(BENCH) pairs --pairs $(PAIRS)
scaling:
	$(BENCH) scaling --pair $(SCALING_PAIR) --sizes $(SIZES)
