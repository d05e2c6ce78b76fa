# libFuzzer targets (clang from Debian: packages clang + libclang-rt-14-dev)
# for the plan parser, the scene parser and the CAN decoders.
#
#   make fuzz [FUZZ_SECONDS=600] [FUZZ_TARGETS="wpf scene can"]
#       runs each target in turn (nice -n 19) for FUZZ_SECONDS; fails on a
#       crash, a hang (-timeout=10 s per input), a sanitizer report or a leak.
#   make test   includes tests/fuzz/test_fuzz.sh: 20 s of each target.
#
# The targets and the code under test are compiled by clang with
# -fsanitize=fuzzer-no-link,address,undefined into $(BUILD)/fuzz/obj (never
# the gcc objects in $(OBJ)); the corpora live in $(BUILD)/fuzz/corpus-NAME,
# seeded at run time from the real files (tests/fuzz/seeds.sh).
FUZZ_CC      ?= clang
FUZZ_CXX     ?= clang++
FUZZ_DIR     := $(BUILD)/fuzz
FUZZ_OBJ     := $(FUZZ_DIR)/obj
FUZZ_SAN     := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
FUZZ_CFLAGS  := -O1 -g -fsanitize=fuzzer-no-link $(FUZZ_SAN) $(WARN)
FUZZ_SECONDS ?= 600
FUZZ_TARGETS ?= wpf scene can

FUZZ_KIN_SRCS := $(wildcard common/kin/*.c) $(wildcard common/soma/*.c)

FUZZ_WPF_SRCS   := tests/fuzz/fuzz_wpf.c common/wpf/wpf_parse.c common/wpf/wpf_values.c common/wpf/wpf_kin.c $(FUZZ_KIN_SRCS)
FUZZ_SCENE_SRCS := tests/fuzz/fuzz_scene.cpp common/scene/scene.cpp common/scene/scene_geom.cpp $(FUZZ_KIN_SRCS)
FUZZ_CAN_SRCS   := tests/fuzz/fuzz_can.c msgs/can/ur5e_can.c

fuzz_objs = $(patsubst %,$(FUZZ_OBJ)/%.o,$(1))

$(FUZZ_OBJ)/%.c.o: %.c
	@mkdir -p $(dir $@)
	$(FUZZ_CC) $(CPPFLAGS_BASE) -std=c11 -D_GNU_SOURCE $(FUZZ_CFLAGS) -c $< -o $@

$(FUZZ_OBJ)/%.cpp.o: %.cpp
	@mkdir -p $(dir $@)
	$(FUZZ_CXX) $(CPPFLAGS_BASE) $(call pc_cflags,yaml-cpp eigen3) $(FUZZ_CFLAGS) -std=c++17 -c $< -o $@

# Code under test belongs to others and is -Werror-clean under gcc (the main
# build); clang's extra warnings are shown but not fatal here.
$(call fuzz_objs,$(filter-out tests/fuzz/%,$(FUZZ_WPF_SRCS) $(FUZZ_SCENE_SRCS) $(FUZZ_CAN_SRCS))): FUZZ_CFLAGS += -Wno-error
# libkin is C99 -pedantic in the main build; the same here.
$(call fuzz_objs,$(FUZZ_KIN_SRCS)): FUZZ_CFLAGS += -std=c99 -pedantic

$(FUZZ_DIR)/fuzz_wpf: $(call fuzz_objs,$(FUZZ_WPF_SRCS))
	$(FUZZ_CC) -fsanitize=fuzzer $(FUZZ_SAN) -o $@ $^ -lm

$(FUZZ_DIR)/fuzz_scene: $(call fuzz_objs,$(FUZZ_SCENE_SRCS))
	$(FUZZ_CXX) -fsanitize=fuzzer $(FUZZ_SAN) -o $@ $^ $(call pc_libs,yaml-cpp) -lm

$(FUZZ_DIR)/fuzz_can: $(call fuzz_objs,$(FUZZ_CAN_SRCS))
	$(FUZZ_CC) -fsanitize=fuzzer $(FUZZ_SAN) -o $@ $^ -lm

FUZZ_BINS := $(FUZZ_DIR)/fuzz_wpf $(FUZZ_DIR)/fuzz_scene $(FUZZ_DIR)/fuzz_can

.PHONY: fuzz fuzz-build
fuzz-build: $(FUZZ_BINS)
fuzz: $(FUZZ_BINS)
	@BUILD=$(BUILD) bash tests/fuzz/run_fuzz.sh $(FUZZ_SECONDS) $(FUZZ_TARGETS)

TESTS     += tests/fuzz/test_fuzz.sh
TEST_DEPS += $(FUZZ_BINS)
-include $(shell find $(FUZZ_OBJ) -name '*.d' 2>/dev/null)
