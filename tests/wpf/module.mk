# Plan format tests: writer -> parser round trip, capacities, corpus agreement
# (C++ test), and `executive --check` over tests/wpf/{good,bad} (script).
WPF_TEST_SRCS := tests/wpf/test_wpf_roundtrip.cpp
WPF_TEST_BIN  := $(BUILD)/tests/wpf/test_wpf_roundtrip

$(call objs,$(WPF_TEST_SRCS)): EXTRA_CXXFLAGS := $(call pc_cflags,eigen3)

$(WPF_TEST_BIN): $(call objs,$(WPF_TEST_SRCS)) $(LIB_WPFW) $(LIB_WPF) $(LIB_KIN) $(LIB_IO)
	@mkdir -p $(dir $@)
	$(CXX) $(LDSAN) -o $@ $^ -lm

TESTS     += $(WPF_TEST_BIN) tests/wpf/check_corpus.sh
TEST_DEPS += $(WPF_TEST_BIN) $(BIN)/executive
