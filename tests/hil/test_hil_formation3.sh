#!/usr/bin/env bash
# Issue 4 item 11, in make test: formation 3 (four pieces, the shortest
# bundled assembly: ~45 s of plan, ~5 min of lockstep physics in the TCG VM,
# ~5 s natively) planned by build/bin/planner (seed 1), checked, and replayed
# over vcan; every piece within 2 mm / 2 deg, no unplanned contact. All five
# run in make validate.
exec bash "$(dirname "${BASH_SOURCE[0]}")/test_hil_planner.sh" scenes/formation3.yaml
