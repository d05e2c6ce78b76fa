# Tests of the planner's motion layer (unit) and of the planner program on
# the bundled formations (integration, run_formations.sh).
PL_TEST_DIR := $(BIN)/tests/planner

$(call objs,tests/planner/test_motion.cpp): EXTRA_CXXFLAGS := $(call pc_cflags,ompl eigen3 ccd yaml-cpp)
$(call objs,tests/planner/test_motion.cpp): EXTRA_CPPFLAGS := -Iplanner -Itests

$(PL_TEST_DIR)/test_motion: $(call objs,tests/planner/test_motion.cpp) $(LIB_PLANMOTION) $(LIB_TRAJ) $(LIB_PLANTASK) $(LIB_SCENE) $(LIB_KIN)
	@mkdir -p $(dir $@)
	$(CXX) $(LDSAN) -o $@ $^ $(call pc_libs,ompl ccd yaml-cpp) -lm

TESTS += $(PL_TEST_DIR)/test_motion
TEST_DEPS += $(PL_TEST_DIR)/test_motion

# Every formation x 20 seeds, validated by plan_check and executive --check,
# determinism, bad input, an infeasible goal, the baseline (two planners at a time).
TESTS += tests/planner/run_formations.sh
TEST_DEPS += $(PLANNER_BIN) $(PLAN_CHECK) $(BIN)/executive

# planner --dump-task: the task JSON against the scene and poses recomputed
# here, the plan unchanged by it, atomic write, bad input.
TESTS += tests/planner/test_dump_task.py

# The order search and the certificate of impossibility (exit 4): a boxed-in
# piece, a cube whose first order fails, determinism.
TESTS += tests/planner/test_certificate.py

# planner --pose-tolerance: the clearance computed here, the formations still
# planned and checked, exit 3 for a tolerance the hand cannot keep.
TESTS += tests/planner/test_pose_tolerance.py
