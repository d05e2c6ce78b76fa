# The planner's motion layer (paper Algorithms 1-4, the baseline, the plan
# output). Included from planner/module.mk, after planner/task/module.mk.
# Its sources include the task layer as "task/...", hence -Iplanner. Users link
#   $(LIB_PLANMOTION) $(LIB_TRAJ) $(LIB_PLANTASK) $(LIB_SCENE) $(LIB_KIN) $(call pc_libs,ompl ccd yaml-cpp)
PLANNER_MOTION_SRCS := planner/motion/arm.cpp planner/motion/motion_kit.cpp planner/motion/stage_world.cpp \
                       planner/motion/assembly_planner.cpp planner/motion/assembly_tree.cpp \
                       planner/motion/baseline.cpp \
                       planner/motion/plan_output.cpp planner/motion/profile.cpp \
                       planner/motion/blend_check.cpp planner/motion/arm_check.cpp planner/motion/open_overlap.cpp
LIB_PLANMOTION      := $(LIBDIR)/libplanmotion.a

$(call objs,$(PLANNER_MOTION_SRCS)): EXTRA_CXXFLAGS := $(call pc_cflags,ompl eigen3 ccd yaml-cpp)
$(call objs,$(PLANNER_MOTION_SRCS)): EXTRA_CPPFLAGS := -Iplanner

$(LIB_PLANMOTION): $(call objs,$(PLANNER_MOTION_SRCS))
	@mkdir -p $(dir $@)
	$(AR) rcs $@ $^
