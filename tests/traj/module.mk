# The trajectory core (common/traj): limits, deviation, stops, line zones.
TRAJ_TEST_BIN := $(BUILD)/tests/traj/test_traj_core

$(TRAJ_TEST_BIN): $(OBJ)/tests/traj/test_traj_core.c.o $(LIB_TRAJ)
	@mkdir -p $(dir $@)
	$(CC) $(LDSAN) -o $@ $^ -lm

TESTS     += $(TRAJ_TEST_BIN)
TEST_DEPS += $(TRAJ_TEST_BIN)
