# tools/scenegen: validation at scale on generated scenes (issue 14).
#   make validate-random [N=20] [SEED=1] [TIME_LIMIT=20] [KINDS=cube,moved] [VCAN=M] [OUT=DIR]
# plans, checks and replays N generated scenes natively (one at a time) and
# writes build/validate-random/{results.json,summary.md,failures/}; VCAN=M
# also replays the first M assembled ones over vcan (the VM: minutes each).
.PHONY: validate-random validate-random-run
validate-random: ensure-deps
	@$(MAKE) --no-print-directory validate-random-run
validate-random-run: $(BIN)/planner $(BIN)/sim $(BIN)/executive $(BIN)/plan_check $(if $(VCAN),vm-assets)
	BUILD=$(BUILD) python3 tools/scenegen/validate_random.py --n $(or $(N),20) --seed $(or $(SEED),1) \
	  --out $(or $(OUT),$(BUILD)/validate-random) $(if $(TIME_LIMIT),--time-limit $(TIME_LIMIT)) \
	  $(if $(KINDS),--kinds $(KINDS)) $(if $(VCAN),--vcan $(VCAN))
