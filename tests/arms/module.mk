# Every UR e-Series arm (issue 17): each model's bundled formation planned,
# checked and replayed natively, and the executive's model-mismatch refusal.
TESTS += tests/arms/test_arm_models.sh
TEST_DEPS += $(PLANNER_BIN) $(PLAN_CHECK) $(BIN)/executive $(BIN)/sim
