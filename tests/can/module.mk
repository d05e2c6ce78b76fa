# The shared CAN link (msgs/can/can_link.h): fd:N over socketpairs, bad specs,
# CAN_RAW on this kernel. No bus needed.
CAN_LINK_TEST := $(BIN)/tests/can/test_can_link

$(call objs,tests/can/test_can_link.c): EXTRA_CPPFLAGS := -Itests

$(CAN_LINK_TEST): $(call objs,tests/can/test_can_link.c) $(LIB_CANPROTO)
	@mkdir -p $(dir $@)
	$(CC) $(LDSAN) -o $@ $^

TESTS     += $(CAN_LINK_TEST)
TEST_DEPS += $(CAN_LINK_TEST)
