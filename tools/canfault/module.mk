# canfault: a fault-injecting userspace CAN gateway between two interfaces
# (tools/canfault/canfault.c; used by tests/faults).
# The sockets come from the shared CAN link in $(LIB_CANPROTO) (msgs/can/can_link.h).
$(BIN)/canfault: $(call objs,tools/canfault/canfault.c) $(LIB_CANPROTO) $(LIB_IO) $(LIB_SIG)
	@mkdir -p $(dir $@)
	$(CC) $(LDSAN) -o $@ $^

BINS += $(BIN)/canfault
