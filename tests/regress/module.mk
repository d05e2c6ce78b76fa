# Regression cases found on generated scenes (tests/regress/README.md).
TESTS     += tests/regress/test_regress.sh tests/regress/test_release.sh
TEST_DEPS += $(BIN)/sim $(BIN)/executive
