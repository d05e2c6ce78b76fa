# Hardware-in-the-loop tests: sim + executive over a real SocketCAN vcan bus
# (in the qemu VM of tools/vm where the host kernel has no CAN).
HIL_PLANGEN := $(BUILD)/tests/hil/make_one_piece_plan
$(call objs,tests/hil/make_one_piece_plan.cpp): EXTRA_CXXFLAGS := $(call pc_cflags,eigen3)

$(HIL_PLANGEN): $(call objs,tests/hil/make_one_piece_plan.cpp) $(LIB_WPFW) $(LIB_SCENE) $(LIB_KIN) $(LIB_IO)
	@mkdir -p $(dir $@)
	$(CXX) $(LDSAN) -o $@ $^ $(call pc_libs,yaml-cpp) -lm

TESTS += tests/hil/test_hil_one_piece.sh
# The planner's plan of the one-piece scene replayed over vcan (~1 min).
TESTS += tests/hil/test_hil_planner.sh
# A whole formation: formation 3 (4 pieces, the shortest bundled assembly)
# planned by build/bin/planner and replayed over vcan (~5 min in the TCG VM).
# All five: make validate.
TESTS += tests/hil/test_hil_formation3.sh
TEST_DEPS += $(HIL_PLANGEN) $(BIN)/sim $(BIN)/executive $(BIN)/planner $(PLAN_CHECK) vm-assets

# make validate: all five formations planned, checked and replayed (long).
.PHONY: validate-run
validate: ensure-deps
	@$(MAKE) --no-print-directory validate-run
validate-run: $(BIN)/planner $(BIN)/plan_check $(BIN)/sim $(BIN)/executive vm-assets
	@bash scripts/validate.sh
