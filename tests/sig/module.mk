# common/sig: the stop-signal set-up every long-running program uses.
$(call objs,tests/sig/test_sig_stop.c): EXTRA_CPPFLAGS := -Itests

$(BUILD)/tests/sig/test_sig_stop: $(call objs,tests/sig/test_sig_stop.c) $(LIB_SIG)
	@mkdir -p $(dir $@)
	$(CC) $(LDSAN) -o $@ $^

TESTS     += $(BUILD)/tests/sig/test_sig_stop
TEST_DEPS += $(BUILD)/tests/sig/test_sig_stop
