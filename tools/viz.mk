# tools/viz: watching it work (owner: visualisation). See tools/viz/README.md.
#
#   make spy [SPY_LOG=FILE] [SPY_URL=URL]   lcm-spy with the project's types
#                                           (SPY_LOG: replay that LCM log into it)
#   make viz                                what the Python tools need: the venv
#                                           (tools/venv.sh), lcm-gen --python
#                                           types, libkin as a shared object, the
#                                           planner (--dump-task), the type jar
#
# Outputs
#   $(GEN)/python/ur5e_msgs/      lcm-gen --python of msgs/*.lcm
#   $(LIBDIR)/libkin_viz.so       common/kin + common/soma built -fPIC, for ctypes
#   $(BIN)/planner                its --dump-task writes the task layer's graphs as JSON
#   build/venv/                   tools/requirements.txt (tools/venv.sh)

VIZ_PY_GEN_DIR   := $(GEN)/python
VIZ_PY_GEN_STAMP := $(GEN)/.lcm_python.stamp
VIZ_LIBKIN_SO    := $(LIBDIR)/libkin_viz.so
VIZ_VENV_STAMP   := $(BUILD)/venv/.requirements
SPY_URL          ?= udpm://239.255.76.67:7667?ttl=0

# Python types: into a scratch directory, then moved into place, so a failed
# lcm-gen leaves nothing half-written.
$(VIZ_PY_GEN_STAMP): $(MSGS_LCM)
	@rm -rf $(GEN)/.lcm_py_tmp && mkdir -p $(GEN)/.lcm_py_tmp
	lcm-gen --python --ppath $(GEN)/.lcm_py_tmp $(MSGS_LCM)
	@rm -rf $(VIZ_PY_GEN_DIR) && mv $(GEN)/.lcm_py_tmp $(VIZ_PY_GEN_DIR)
	@touch $@

# The kinematics, geometry, gripper and Soma sources themselves (one source
# of truth), as a shared object for Python's ctypes. Never sanitized: ctypes
# cannot load an ASan object into a plain python.
$(VIZ_LIBKIN_SO): $(KIN_SRCS) $(wildcard common/kin/*.h common/soma/*.h)
	@mkdir -p $(dir $@)
	$(CC) -shared -fPIC -std=c99 -pedantic $(WARN) -O2 -g -Icommon -o $@.tmp $(KIN_SRCS) -lm
	@mv $@.tmp $@

$(VIZ_VENV_STAMP): tools/requirements.txt tools/venv.sh
	bash tools/venv.sh

VIZ_DEPS := $(VIZ_PY_GEN_STAMP) $(VIZ_LIBKIN_SO) $(VIZ_VENV_STAMP) $(LCM_JAR)
# orientation_graph.py runs the planner's --dump-task.
ifneq ($(wildcard planner/main.cpp),)
VIZ_DEPS += $(PLANNER_BIN)
endif

.PHONY: viz spy spy-run
viz: $(VIZ_DEPS)

spy: ensure-deps
	@$(MAKE) --no-print-directory spy-run
spy-run: $(LCM_JAR)
	bash tools/viz/spy.sh --url '$(SPY_URL)' $(if $(SPY_LOG),--log '$(SPY_LOG)')

