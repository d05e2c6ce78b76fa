# libio: atomic file writing (temporary file + fsync + rename), C11, no heap,
# no stdio; for C and C++ programs alike.
IO_SRCS := common/io/atomic_file.c
LIB_IO  := $(LIBDIR)/libio.a

$(LIB_IO): $(call objs,$(IO_SRCS))
	@mkdir -p $(dir $@)
	$(AR) rcs $@ $^
