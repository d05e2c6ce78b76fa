# tools/: developer and harness tools.
#
# The vcan VM (tools/vm, see tools/vm/README.md):
#   make vm-setup        fetch Debian's kernel and build the cached VM assets
#                        under build/vm (idempotent; tools/vm/setup.sh)
#   make hil SCENE=scenes/X.yaml PLAN=build/X.plan [HIL_MODE=lockstep|realtime]
#                        run sim + executive over vcan0 (tools/vm/hil.sh)
VM_DIR_MK    := $(BUILD)/vm
VM_ASSETS    := $(VM_DIR_MK)/vmlinux $(VM_DIR_MK)/base.cpio $(VM_DIR_MK)/kernel.env
VM_STAMP     := $(VM_DIR_MK)/.stamp

.PHONY: vm-setup vm-assets hil hil-run

# Always asks setup.sh (cheap when cached: it checks the .deb, busybox, init
# and itself).
vm-setup:
	bash tools/vm/setup.sh

# File-based variant for TEST_DEPS: rebuilt only when the inputs change.
$(VM_STAMP): tools/vm/setup.sh tools/vm/init
	bash tools/vm/setup.sh
	@mkdir -p $(dir $@) && touch $@
vm-assets: $(VM_STAMP)

# With no SCENE and PLAN, hil.sh plans and replays formation 1 (it says so).
hil: ensure-deps
	@$(MAKE) --no-print-directory hil-run
hil-run: $(filter $(BIN)/sim $(BIN)/executive $(BIN)/planner,$(BINS)) vm-assets
	SCENE="$(SCENE)" PLAN="$(PLAN)" bash tools/vm/hil.sh
-include tools/viz.mk
-include tools/canfault/module.mk
-include tools/scenegen/scenegen.mk
