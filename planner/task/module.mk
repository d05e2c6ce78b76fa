# The planner's task layer and collision module (owner: task layer).
# Included from planner/module.mk. Users link
#   $(LIB_PLANTASK) $(LIB_SCENE) $(LIB_KIN) $(call pc_libs,ccd yaml-cpp)
PLANNER_TASK_SRCS := planner/task/collision.cpp planner/task/robot_model.cpp planner/task/task_grasps.cpp \
                     planner/task/task.cpp planner/task/task_reach.cpp \
                     planner/task/task_regrasp.cpp planner/task/task_sequence.cpp planner/task/task_certify.cpp \
                     planner/task/task_json.cpp
LIB_PLANTASK      := $(LIBDIR)/libplantask.a

$(call objs,$(PLANNER_TASK_SRCS)): EXTRA_CXXFLAGS := $(call pc_cflags,eigen3 ccd yaml-cpp)

$(LIB_PLANTASK): $(call objs,$(PLANNER_TASK_SRCS))
	@mkdir -p $(dir $@)
	$(AR) rcs $@ $^
