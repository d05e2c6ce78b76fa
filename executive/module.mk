# executive: C11 real-time plan executive (see issue 3).
# libexecutive.a holds everything but main.c, so the tests link the same code.
EXEC_SRCS := $(wildcard executive/*.c)
EXEC_LIB_SRCS := $(filter-out executive/main.c,$(EXEC_SRCS))
LIB_EXEC := $(LIBDIR)/libexecutive.a

$(call objs,$(EXEC_SRCS)): EXTRA_CFLAGS := $(call pc_cflags,lcm)
$(call objs,$(EXEC_SRCS)): | $(LCM_GEN_STAMP)

$(LIB_EXEC): $(call objs,$(EXEC_LIB_SRCS))
	@mkdir -p $(dir $@)
	$(AR) rcs $@ $^

EXEC_LINK_LIBS := $(LIB_EXEC) $(LIB_TRAJ) $(LIB_WPF) $(LIB_CANPROTO) $(LIB_LCMTYPES) $(LIB_KIN) $(LIB_IO) $(LIB_SIG)

$(BIN)/executive: $(call objs,executive/main.c) $(EXEC_LINK_LIBS)
	@mkdir -p $(dir $@)
	$(CC) $(LDSAN) -o $@ $^ $(call pc_libs,lcm) -lm

BINS += $(BIN)/executive

# exec-cmd: send pause/resume/abort/estop on LCM (operator and tests).
$(call objs,executive/tools/exec_cmd.c): EXTRA_CFLAGS := $(call pc_cflags,lcm)
$(call objs,executive/tools/exec_cmd.c): | $(LCM_GEN_STAMP)
$(BIN)/exec-cmd: $(call objs,executive/tools/exec_cmd.c) $(LIB_LCMTYPES)
	@mkdir -p $(dir $@)
	$(CC) $(LDSAN) -o $@ $^ $(call pc_libs,lcm)

BINS += $(BIN)/exec-cmd
