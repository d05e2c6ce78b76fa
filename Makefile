# Top-level, non-recursive build. Every module contributes a <dir>/module.mk
# that lists its sources, binaries and tests (see "Module conventions" below).
#
#   make            build everything into build/
#   make deps       install the Debian packages (idempotent)
#   make test       deps (when missing) + build + the whole test suite
#   make demo       deps (when missing) + build + the demo
#   make install PREFIX=/usr/local
#   make clean

# BUILD=DIR puts every output under DIR. SAN=1 defaults to build-san/, so the
# sanitized objects never mix with build/'s (make does not track flags).
ifeq ($(SAN),1)
BUILD   ?= build-san
endif
BUILD   ?= build
BIN     := $(BUILD)/bin
OBJ     := $(BUILD)/obj
LIBDIR  := $(BUILD)/lib
GEN     := $(BUILD)/gen
PREFIX  ?= /usr/local

CC      ?= cc
CXX     ?= c++
OPT     ?= -O2 -g
WARN    := -Wall -Wextra -Werror
# SAN=1 builds everything with ASan and UBSan.
ifeq ($(SAN),1)
OPT     += -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all
LDSAN   := -fsanitize=address,undefined
endif

# Packages found through pkg-config. OMPL's .pc injects -std=c++14, so the
# C++ standard is given after the pkg-config flags.
PKGS_ALL := ompl eigen3 ccd ode lcm yaml-cpp
pc_cflags = $(shell pkg-config --cflags $(1) 2>/dev/null)
pc_libs   = $(shell pkg-config --libs $(1) 2>/dev/null | sed 's/-L_link_dirs-NOTFOUND//')

CPPFLAGS_BASE := -Icommon -I$(GEN) -MMD -MP
CFLAGS_BASE   := -std=c11 -D_GNU_SOURCE $(WARN) $(OPT)
CXXFLAGS_BASE := $(WARN) $(OPT)

objs = $(patsubst %,$(OBJ)/%.o,$(1))

.PHONY: all deps ensure-deps test test-run demo demo-run clean install bench validate hil spy
.DEFAULT_GOAL := all

BINS      :=
TESTS     :=
TEST_DEPS :=
INSTALL_BINS :=

# ---- Module conventions -------------------------------------------------
# A module.mk may
#   - add C or C++ sources and link rules for its binaries/libraries,
#     using $(call objs,SRCS) to name objects built by the pattern rules below;
#   - set per-module flags as target-specific variables on its objects:
#       $(call objs,$(FOO_SRCS)): EXTRA_CXXFLAGS := $(call pc_cflags,ompl)
#   - append binaries to BINS, test programs/scripts to TESTS (each must print
#     TAP-style lines "ok - NAME" / "not ok - NAME" and exit non-zero on
#     failure), and anything tests need built to TEST_DEPS.
include common/module.mk
include msgs/module.mk
-include planner/module.mk
-include executive/module.mk
-include sim/module.mk
-include tools/module.mk
-include tests/module.mk
-include bench/bench.mk

$(OBJ)/%.c.o: %.c
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS_BASE) $(EXTRA_CPPFLAGS) $(CFLAGS_BASE) $(EXTRA_CFLAGS) -c $< -o $@

# The C++ standard comes last so it wins over OMPL's injected -std=c++14.
$(OBJ)/%.cpp.o: %.cpp
	@mkdir -p $(dir $@)
	$(CXX) $(CPPFLAGS_BASE) $(EXTRA_CPPFLAGS) $(EXTRA_CXXFLAGS) $(CXXFLAGS_BASE) -std=c++17 -c $< -o $@

all: $(BINS)

deps:
	bash scripts/deps.sh

# The deps step: scripts/deps.sh asks dpkg for every package the project
# needs and calls apt-get only when one is missing (pkg-config alone cannot
# see runtime tools such as qemu, Xvfb or clang), so a fresh Debian 12
# machine gets set up by `make test` alone and a set-up one loses ~1 s.
ensure-deps:
	@bash scripts/deps.sh

# Every entry point a user types first (test, demo, hil, validate, bench,
# spy) runs the deps step and then its -run twin in a sub-make: the
# pkg-config flags are read when make parses the files, so they must be
# read again after a fresh machine got its packages.
test: ensure-deps
	@$(MAKE) --no-print-directory test-run

test-run: $(BINS) $(TEST_DEPS)
	@BUILD=$(BUILD) bash tests/run.sh $(TESTS)

demo: ensure-deps
	@$(MAKE) --no-print-directory demo-run

# The replay boots the vcan VM: its kernel and initramfs come with it.
demo-run: $(BINS) vm-assets
	@bash scripts/demo.sh

install: $(BINS)
	install -d $(DESTDIR)$(PREFIX)/bin
	install -m 0755 $(BINS) $(DESTDIR)$(PREFIX)/bin/

clean:
	rm -rf $(BUILD)

-include $(shell find $(OBJ) -name '*.d' 2>/dev/null)
