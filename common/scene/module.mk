# libscene: scene file format v1 parser and validator (C++17, yaml-cpp, Eigen).
# Users link $(LIB_SCENE) $(LIB_KIN) $(call pc_libs,yaml-cpp).
SCENE_SRCS := common/scene/scene.cpp common/scene/scene_geom.cpp
LIB_SCENE  := $(LIBDIR)/libscene.a

$(call objs,$(SCENE_SRCS)): EXTRA_CXXFLAGS := $(call pc_cflags,yaml-cpp eigen3)

$(LIB_SCENE): $(call objs,$(SCENE_SRCS))
	@mkdir -p $(dir $@)
	$(AR) rcs $@ $^
