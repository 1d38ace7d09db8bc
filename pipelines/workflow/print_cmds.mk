# Read after match.mk by pipelines/Snakefile: prints every stage's command
# line as match.mk expands it for the given parameters, one "stage<TAB>command"
# line each, so the Snakefile reruns a stage exactly when its command changes
# (as match.mk's stamp files do for make).
$(foreach s,$(STAGES),$(info $(s)	$(strip $(CMD_$(s)))))
print-cmds: ; @:
.PHONY: print-cmds
