# The shared CAN link (msgs/can/can_link.h): fd:N over socketpairs, bad specs,
# CAN_RAW on this kernel. No bus needed.
CAN_LINK_TEST := $(BIN)/tests/can/test_can_link

$(call objs,tests/can/test_can_link.c): EXTRA_CPPFLAGS := -Itests

$(CAN_LINK_TEST): $(call objs,tests/can/test_can_link.c) $(LIB_CANPROTO)
	@mkdir -p $(dir $@)
	$(CC) $(LDSAN) -o $@ $^

TESTS     += $(CAN_LINK_TEST)
TEST_DEPS += $(CAN_LINK_TEST)

# tools/canfault between two fd: links on the host (its fault logic and the
# shared link without a bus; the vcan fault suite is tests/faults).
TESTS     += tests/can/test_canfault_fdlink.py
TEST_DEPS += $(BIN)/canfault

# The same program on a real vcan (the VM where the host has no CAN): the
# CAN_RAW path and the SO_RXQ_OVFL drop count (one short boot).
TESTS     += tests/can/test_can_link_vm.sh
TEST_DEPS += vm-assets
