# msgs tests: CAN codec golden frames, DBC vs golden frames (cantools), LCM types.
MSGS_TEST_DIR := $(BIN)/tests/msgs

$(call objs,tests/msgs/test_can_codec.c): EXTRA_CPPFLAGS := -Itests

$(MSGS_TEST_DIR)/test_can_codec: $(call objs,tests/msgs/test_can_codec.c) $(LIB_CANPROTO)
	@mkdir -p $(dir $@)
	$(CC) $(LDSAN) -o $@ $^ -lm

TESTS     += $(MSGS_TEST_DIR)/test_can_codec
TEST_DEPS += $(MSGS_TEST_DIR)/test_can_codec

TESTS += tests/msgs/test_dbc_golden.sh

# LCM types: C and C++ round trips (driven by test_lcm_types.sh, which also
# checks the generated files, the jar and a Java decode).
$(call objs,tests/msgs/test_lcm_types.c): EXTRA_CPPFLAGS := -Itests -Itests/msgs
$(call objs,tests/msgs/test_lcm_types.c): EXTRA_CFLAGS := $(call pc_cflags,lcm)
$(call objs,tests/msgs/test_lcm_types.c): | $(LCM_GEN_STAMP)
$(call objs,tests/msgs/test_lcm_types_cpp.cpp): EXTRA_CPPFLAGS := -Itests -Itests/msgs
$(call objs,tests/msgs/test_lcm_types_cpp.cpp): EXTRA_CXXFLAGS := $(call pc_cflags,lcm)
$(call objs,tests/msgs/test_lcm_types_cpp.cpp): | $(LCM_GEN_STAMP)

$(MSGS_TEST_DIR)/test_lcm_types: $(call objs,tests/msgs/test_lcm_types.c) $(LIB_LCMTYPES)
	@mkdir -p $(dir $@)
	$(CC) $(LDSAN) -o $@ $^ $(call pc_libs,lcm)

$(MSGS_TEST_DIR)/test_lcm_types_cpp: $(call objs,tests/msgs/test_lcm_types_cpp.cpp) $(LIB_LCMTYPES)
	@mkdir -p $(dir $@)
	$(CXX) $(LDSAN) -o $@ $^ $(call pc_libs,lcm)

TESTS     += tests/msgs/test_lcm_types.sh
TEST_DEPS += $(MSGS_TEST_DIR)/test_lcm_types $(MSGS_TEST_DIR)/test_lcm_types_cpp $(LCM_JAR)

# LCM publish/subscribe of every type inside a private network namespace.
$(call objs,tests/msgs/test_lcm_pubsub.c): EXTRA_CPPFLAGS := -Itests -Itests/msgs
$(call objs,tests/msgs/test_lcm_pubsub.c): EXTRA_CFLAGS := $(call pc_cflags,lcm)
$(call objs,tests/msgs/test_lcm_pubsub.c): | $(LCM_GEN_STAMP)

$(MSGS_TEST_DIR)/test_lcm_pubsub: $(call objs,tests/msgs/test_lcm_pubsub.c) $(LIB_LCMTYPES)
	@mkdir -p $(dir $@)
	$(CC) $(LDSAN) -o $@ $^ $(call pc_libs,lcm)

TESTS     += tests/msgs/test_lcm_pubsub.sh
TEST_DEPS += $(MSGS_TEST_DIR)/test_lcm_pubsub

# The codec header compiled and used from C++.
$(call objs,tests/msgs/test_can_cpp.cpp): EXTRA_CPPFLAGS := -Itests

$(MSGS_TEST_DIR)/test_can_cpp: $(call objs,tests/msgs/test_can_cpp.cpp) $(LIB_CANPROTO)
	@mkdir -p $(dir $@)
	$(CXX) $(LDSAN) -o $@ $^ -lm

TESTS     += $(MSGS_TEST_DIR)/test_can_cpp
TEST_DEPS += $(MSGS_TEST_DIR)/test_can_cpp

# msgs/lcm_channels.h and msgs/lcm_channels.py agree, and match LCM_CHANNELS.md.
TESTS     += tests/msgs/test_lcm_channels.py
