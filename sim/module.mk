# sim: ODE model of the UR5e, the gripper, the table and the pieces, as the
# arm's and the gripper's CAN nodes (see sim/README.md).
#   $(LIB_SIM)  the physics world, the unplanned-contact monitor, the report
#               writer and the CAN node logic (frames in/out, no socket);
#               tests link it directly (with $(LIB_CANPROTO))
#   $(BIN)/sim  the program: $(LIB_SIM) + SocketCAN node + LCM publisher
SIM_LIB_SRCS  := sim/sim_world.cpp sim/sim_step.cpp sim/sim_contacts.cpp sim/sim_monitor.cpp sim/sim_report.cpp sim/sim_node.cpp \
                 sim/sim_perturb.cpp sim/sim_grip_status.cpp sim/sim_hand.cpp
SIM_MAIN_SRCS := sim/sim_main.cpp sim/sim_can.cpp sim/sim_lcm.cpp
LIB_SIM       := $(LIBDIR)/libsim.a

SIM_CXXFLAGS := $(call pc_cflags,ode eigen3)
$(call objs,$(SIM_LIB_SRCS)): EXTRA_CXXFLAGS := $(SIM_CXXFLAGS)
$(call objs,$(SIM_MAIN_SRCS)): EXTRA_CXXFLAGS := $(SIM_CXXFLAGS) $(call pc_cflags,lcm)
$(call objs,$(SIM_MAIN_SRCS)): | $(LCM_GEN_STAMP)

$(LIB_SIM): $(call objs,$(SIM_LIB_SRCS))
	@mkdir -p $(dir $@)
	@rm -f $@
	$(AR) rcs $@ $^

# What a program linking the world needs, in link order.
SIM_WORLD_LIBS := $(LIB_SIM) $(LIB_SCENE) $(LIB_KIN) $(LIB_CANPROTO) $(LIB_IO)
SIM_WORLD_LDLIBS := $(call pc_libs,ode yaml-cpp) -lm

$(BIN)/sim: $(call objs,$(SIM_MAIN_SRCS)) $(SIM_WORLD_LIBS) $(LIB_SIG)
	@mkdir -p $(dir $@)
	$(CXX) $(LDSAN) -o $@ $(call objs,$(SIM_MAIN_SRCS)) $(SIM_WORLD_LIBS) $(LIB_SIG) $(SIM_WORLD_LDLIBS) $(call pc_libs,lcm)

BINS += $(BIN)/sim
