# libsig: the stop-signal set-up shared by the long-running programs (C11,
# callable from C++).
SIG_SRCS := common/sig/sig_stop.c
LIB_SIG  := $(LIBDIR)/libsig.a

$(LIB_SIG): $(call objs,$(SIG_SRCS))
	@mkdir -p $(dir $@)
	$(AR) rcs $@ $^
