# libwpf: strict C11 parser of the plan (waypoint) file format v1 (executive).
# libwpfwriter: C++17 writer of the same format (planner, tests).
# Both need $(LIB_KIN) at link time (joint limits, FK).
WPF_SRCS  := common/wpf/wpf_parse.c common/wpf/wpf_values.c common/wpf/wpf_kin.c
WPFW_SRCS := common/wpf/wpf_writer.cpp
LIB_WPF   := $(LIBDIR)/libwpf.a
LIB_WPFW  := $(LIBDIR)/libwpfwriter.a

$(call objs,$(WPFW_SRCS)): EXTRA_CXXFLAGS := $(call pc_cflags,eigen3)

$(LIB_WPF): $(call objs,$(WPF_SRCS))
	@mkdir -p $(dir $@)
	$(AR) rcs $@ $^

$(LIB_WPFW): $(call objs,$(WPFW_SRCS))
	@mkdir -p $(dir $@)
	$(AR) rcs $@ $^
