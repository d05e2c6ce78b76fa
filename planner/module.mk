# The planner: task layer (planner/task.mk, owner: task layer) + motion layer.
include planner/task.mk

PLANNER_MOTION_SRCS := planner/arm.cpp planner/motion_kit.cpp planner/stage_world.cpp \
                       planner/assembly_planner.cpp planner/baseline.cpp planner/plan_output.cpp \
                       planner/profile.cpp
PLANNER_MAIN_SRCS   := planner/main.cpp
LIB_PLANMOTION      := $(LIBDIR)/libplanmotion.a
PLANNER_BIN         := $(BIN)/planner

$(call objs,$(PLANNER_MOTION_SRCS) $(PLANNER_MAIN_SRCS)): EXTRA_CXXFLAGS := $(call pc_cflags,ompl eigen3 ccd yaml-cpp)

$(LIB_PLANMOTION): $(call objs,$(PLANNER_MOTION_SRCS))
	@mkdir -p $(dir $@)
	$(AR) rcs $@ $^

$(PLANNER_BIN): $(call objs,$(PLANNER_MAIN_SRCS)) $(LIB_PLANMOTION) $(LIB_PLANTASK) $(LIB_WPFW) $(LIB_SCENE) $(LIB_KIN) $(LIB_IO)
	@mkdir -p $(dir $@)
	$(CXX) $(LDSAN) -o $@ $^ $(call pc_libs,ompl ccd yaml-cpp) -lm

BINS += $(PLANNER_BIN)
