# common/io tests: the atomic file writer.
IO_TEST_BIN := $(BIN)/tests/io/test_atomic_file

$(call objs,tests/io/test_atomic_file.c): EXTRA_CPPFLAGS := -Itests

$(IO_TEST_BIN): $(call objs,tests/io/test_atomic_file.c) $(LIB_IO)
	@mkdir -p $(dir $@)
	$(CC) $(LDSAN) -o $@ $^

TESTS     += $(IO_TEST_BIN)
TEST_DEPS += $(IO_TEST_BIN)
# tools/pylib/atomic_write.py, the Python tools' twin of it.
TESTS     += tests/io/test_atomic_write.py
