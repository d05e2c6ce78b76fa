# Hardware-in-the-loop tests: sim + executive over a real SocketCAN vcan bus
# (in the qemu VM of tools/vm where the host kernel has no CAN).
HIL_PLANGEN := $(BUILD)/tests/hil/make_one_piece_plan
$(call objs,tests/hil/make_one_piece_plan.cpp): EXTRA_CXXFLAGS := $(call pc_cflags,eigen3)

$(HIL_PLANGEN): $(call objs,tests/hil/make_one_piece_plan.cpp) $(LIB_WPFW) $(LIB_SCENE) $(LIB_KIN)
	@mkdir -p $(dir $@)
	$(CXX) $(LDSAN) -o $@ $^ $(call pc_libs,yaml-cpp) -lm

TESTS += tests/hil/test_hil_one_piece.sh
# The planner's plan of formation 3 replayed over vcan (test_hil_planner.sh
# SCENE does any scene by hand, e.g. tests/hil/one_piece.yaml).
TESTS += tests/hil/test_hil_formation3.sh
TEST_DEPS += $(HIL_PLANGEN) $(BIN)/sim $(BIN)/executive $(BIN)/planner $(PLAN_CHECK) vm-assets

# make validate: all five formations planned, checked and replayed (long).
validate: $(BIN)/planner $(BIN)/plan_check $(BIN)/sim $(BIN)/executive vm-assets
	@bash scripts/validate.sh
