# Sim tests without any bus: they build a World (and the CAN node logic) and
# step it directly.
SIM_TEST_NAMES   := test_sim_rest test_sim_dyn test_sim_servo test_sim_grasp test_sim_report test_sim_node test_sim_rt_jitter test_sim_blowup test_sim_perturb test_sim_grip_align
SIM_TEST_BINS    := $(patsubst %,$(BUILD)/tests/sim/%,$(SIM_TEST_NAMES))
SIM_TEST_HELPERS := tests/sim/sim_test_scene.cpp tests/sim/sim_test_drive.cpp
SIM_TEST_OBJS    := $(call objs,$(patsubst %,tests/sim/%.cpp,$(SIM_TEST_NAMES)) $(SIM_TEST_HELPERS))

$(SIM_TEST_OBJS): EXTRA_CXXFLAGS := $(SIM_CXXFLAGS)
$(SIM_TEST_OBJS): EXTRA_CPPFLAGS := -I. -Itests

$(BUILD)/tests/sim/%: $(OBJ)/tests/sim/%.cpp.o $(call objs,$(SIM_TEST_HELPERS)) $(SIM_WORLD_LIBS)
	@mkdir -p $(dir $@)
	$(CXX) $(LDSAN) -o $@ $(OBJ)/tests/sim/$*.cpp.o $(call objs,$(SIM_TEST_HELPERS)) $(SIM_WORLD_LIBS) $(SIM_WORLD_LDLIBS)

# LCM: the publisher plus an in-process subscriber, run by a script inside
# its own network namespace.
SIM_LCM_TEST := $(BUILD)/tests/sim/test_sim_lcm
$(call objs,tests/sim/test_sim_lcm.cpp): EXTRA_CXXFLAGS := $(SIM_CXXFLAGS) $(call pc_cflags,lcm)
$(call objs,tests/sim/test_sim_lcm.cpp): EXTRA_CPPFLAGS := -I. -Itests
$(call objs,tests/sim/test_sim_lcm.cpp): | $(LCM_GEN_STAMP)
$(SIM_LCM_TEST): $(call objs,tests/sim/test_sim_lcm.cpp sim/sim_lcm.cpp) $(call objs,$(SIM_TEST_HELPERS)) $(SIM_WORLD_LIBS)
	@mkdir -p $(dir $@)
	$(CXX) $(LDSAN) -o $@ $(call objs,tests/sim/test_sim_lcm.cpp sim/sim_lcm.cpp) $(call objs,$(SIM_TEST_HELPERS)) \
	  $(SIM_WORLD_LIBS) $(SIM_WORLD_LDLIBS) $(call pc_libs,lcm)

TESTS += $(SIM_TEST_BINS) tests/sim/test_sim_lcm.sh
TEST_DEPS += $(SIM_TEST_BINS) $(SIM_LCM_TEST)

# The sim's fd: development link (sim/sim_can.cpp): frames queued before the
# peer left are still read, then end of file.
SIM_FDLINK_TEST := $(BUILD)/tests/sim/test_sim_fdlink
$(call objs,tests/sim/test_sim_fdlink.cpp): EXTRA_CXXFLAGS := $(SIM_CXXFLAGS)
$(call objs,tests/sim/test_sim_fdlink.cpp): EXTRA_CPPFLAGS := -I. -Itests
$(SIM_FDLINK_TEST): $(call objs,tests/sim/test_sim_fdlink.cpp sim/sim_can.cpp) $(SIM_WORLD_LIBS)
	@mkdir -p $(dir $@)
	$(CXX) $(LDSAN) -o $@ $(call objs,tests/sim/test_sim_fdlink.cpp sim/sim_can.cpp) $(SIM_WORLD_LIBS) $(SIM_WORLD_LDLIBS)
TESTS += $(SIM_FDLINK_TEST)
TEST_DEPS += $(SIM_FDLINK_TEST)
