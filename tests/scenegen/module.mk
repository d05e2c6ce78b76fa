# tools/scenegen: the Soma cube solver and the scene generator.
SOMA_EXPORT_SRCS := tests/scenegen/soma_export.c
SOMA_EXPORT      := $(BIN)/tests/soma_export

$(SOMA_EXPORT): $(call objs,$(SOMA_EXPORT_SRCS)) $(LIB_KIN)
	@mkdir -p $(dir $@)
	$(CC) $(LDSAN) -o $@ $^ -lm

TESTS     += tests/scenegen/test_soma_cube.py
TEST_DEPS += $(SOMA_EXPORT)

TESTS     += tests/scenegen/test_scenegen.py
TEST_DEPS += $(BIN)/planner

TESTS     += tests/scenegen/test_validate_random.py
