# VM / vcan tests: one boot of the vcan VM (tools/vm) runs several checks.
VMTEST_DIR := $(BUILD)/tests/vm
VMTEST_CAN_STREAM := $(VMTEST_DIR)/can_stream
VMTEST_LCM_RT     := $(VMTEST_DIR)/lcm_roundtrip

$(VMTEST_CAN_STREAM): $(call objs,tests/vm/can_stream.c) $(LIB_SIG)
	@mkdir -p $(dir $@)
	$(CC) $^ -o $@ $(LDSAN)

$(call objs,tests/vm/lcm_roundtrip.c): EXTRA_CFLAGS := $(call pc_cflags,lcm)
$(VMTEST_LCM_RT): $(call objs,tests/vm/lcm_roundtrip.c)
	@mkdir -p $(dir $@)
	$(CC) $^ -o $@ $(call pc_libs,lcm) $(LDSAN)

TESTS     += tests/vm/test_vcan_vm.sh
# tools/vm/hil.sh with stand-ins: inputs and output from anywhere, the default replay
TESTS     += tests/vm/test_hil_inputs.sh
TEST_DEPS += $(VMTEST_CAN_STREAM) $(VMTEST_LCM_RT) $(BIN)/planner vm-assets
