# Kinematics, gripper and UR5e collision geometry tests (common/kin): one
# program each, sharing the reference math of tests/kin/kin_test_util.h;
# test_so3: common/kin/so3, the rotation log/exp near 0 and pi, the 6x6 solve;
# test_kin_models: the four UR e-Series tables, IK round trips for each;
# test_kin_fast: the planner's fast paths (sigma threshold, rigid product).
KIN_TEST_DIR   := $(BIN)/tests/kin
KIN_TEST_NAMES := test_kin test_kin_gripper test_kin_shapes test_kin_models test_soma test_so3 test_grasp_limits test_kin_fast
KIN_TEST_BINS  := $(patsubst %,$(KIN_TEST_DIR)/%,$(KIN_TEST_NAMES))

$(call objs,$(patsubst %,tests/kin/%.c,$(KIN_TEST_NAMES))): EXTRA_CPPFLAGS := -Itests

$(KIN_TEST_DIR)/%: $(OBJ)/tests/kin/%.c.o $(LIB_KIN)
	@mkdir -p $(dir $@)
	$(CC) $(LDSAN) -o $@ $^ -lm

TESTS     += $(KIN_TEST_BINS)
TEST_DEPS += $(KIN_TEST_BINS)
