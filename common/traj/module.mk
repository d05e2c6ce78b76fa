# libtraj: the trajectory core (C99, no allocation): jerk-limited time
# parameterisation of joint polylines with blends, and line profiles with
# contact zones. Used by the executive at plan load and by the planner.
TRAJ_SRCS := $(wildcard common/traj/*.c)
LIB_TRAJ  := $(LIBDIR)/libtraj.a

$(call objs,$(TRAJ_SRCS)): EXTRA_CFLAGS := -std=c99 -pedantic

$(LIB_TRAJ): $(call objs,$(TRAJ_SRCS))
	@mkdir -p $(dir $@)
	$(AR) rcs $@ $^
