# Hardware-in-the-loop tests: sim + executive over a real SocketCAN vcan bus
# (in the qemu VM of tools/vm where the host kernel has no CAN).
HIL_PLANGEN := $(BUILD)/tests/hil/make_one_piece_plan
$(call objs,tests/hil/make_one_piece_plan.cpp): EXTRA_CXXFLAGS := $(call pc_cflags,eigen3)

$(HIL_PLANGEN): $(call objs,tests/hil/make_one_piece_plan.cpp) $(LIB_WPFW) $(LIB_SCENE) $(LIB_KIN)
	@mkdir -p $(dir $@)
	$(CXX) $(LDSAN) -o $@ $^ $(call pc_libs,yaml-cpp) -lm

TESTS += tests/hil/test_hil_one_piece.sh
# The planner's plan of the one-piece scene replayed over vcan (~1 min).
TESTS += tests/hil/test_hil_planner.sh
# Planner plans of whole formations replayed over vcan are NOT in make test
# yet: run by hand (tests/hil/test_hil_formation3.sh, or test_hil_planner.sh
# SCENE; all five: make validate). Measured 2026-12-14 on formation 3, seed 1:
# one planner build's plan replayed clean (4 pieces within 0.84 mm / 0.14
# deg, no unplanned contact); three later plans (other grasps and place
# directions) pushed a placed neighbour by 2-28 mm: a piece sits up to ~1 mm
# off in the hand after a carry, more than the sim's 0.5 mm gap between
# neighbouring pieces (issue 4 note).
TEST_DEPS += $(HIL_PLANGEN) $(BIN)/sim $(BIN)/executive $(BIN)/planner $(PLAN_CHECK) vm-assets

# make validate: all five formations planned, checked and replayed (long).
validate: $(BIN)/planner $(BIN)/plan_check $(BIN)/sim $(BIN)/executive vm-assets
	@bash scripts/validate.sh
