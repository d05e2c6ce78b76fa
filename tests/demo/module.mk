# tests/demo: the tools make demo adds (closing table, replay progress).
TESTS     += tests/demo/test_demo_tools.sh
TEST_DEPS += $(VIZ_DEPS)
