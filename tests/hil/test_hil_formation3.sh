#!/usr/bin/env bash
# Issue 4 item 11, by hand (not in make test yet, see tests/hil/module.mk):
# formation 3 (four pieces, the shortest bundled assembly: ~47 s of plan,
# ~5-8 min of lockstep physics in the TCG VM) planned by build/bin/planner and
# replayed over vcan; all five run in make validate.
exec bash "$(dirname "${BASH_SOURCE[0]}")/test_hil_planner.sh" scenes/formation3.yaml
