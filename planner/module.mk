# The planner: task layer (planner/task/, libplantask, owner: task layer) +
# motion layer (planner/motion/, libplanmotion) + the program (main.cpp).
include planner/task/module.mk
include planner/motion/module.mk

PLANNER_MAIN_SRCS   := planner/main.cpp
PLANNER_BIN         := $(BIN)/planner

$(call objs,$(PLANNER_MAIN_SRCS)): EXTRA_CXXFLAGS := $(call pc_cflags,ompl eigen3 ccd yaml-cpp)
$(call objs,$(PLANNER_MAIN_SRCS)): EXTRA_CPPFLAGS := -Iplanner

$(PLANNER_BIN): $(call objs,$(PLANNER_MAIN_SRCS)) $(LIB_PLANMOTION) $(LIB_TRAJ) $(LIB_PLANTASK) $(LIB_WPFW) $(LIB_SCENE) $(LIB_KIN) $(LIB_IO)
	@mkdir -p $(dir $@)
	$(CXX) $(LDSAN) -o $@ $^ $(call pc_libs,ompl ccd yaml-cpp) -lm

BINS += $(PLANNER_BIN)
