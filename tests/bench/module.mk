# Smoke test of the benchmark harness (make bench, bench/): one formation, one
# seed, sub-second durations, no VM (end to end: one native replay over a
# socketpair, a few seconds; the executive's loop: one 2 s real-time replay per
# rate against the sim and one against build/bench/servo_peer, each stopped by
# SIGINT, and one lockstep replay). It checks that every stage
# still produces well-formed output (OMPL log read back by OMPL's own parser,
# the executive's --latency-out histograms that add up, the heap-call counter
# alloc_count.so on the real executive and its positive control alloc_probe);
# it asserts no timing.
TESTS     += tests/bench/test_bench_smoke.sh
TEST_DEPS += $(BUILD)/bench/exec_bench $(BUILD)/bench/sim_bench $(BUILD)/bench/ompl_status_names \
             $(BUILD)/bench/alloc_count.so $(BUILD)/bench/alloc_probe $(BUILD)/bench/link_cost \
             $(BUILD)/bench/servo_peer $(VIZ_VENV_STAMP)

# build/bench/servo_peer (the ideal-servo arm and gripper nodes bench section 2
# times the executive against): its protocol over a socketpair, checked with
# cantools from the DBC; its bad-input errors; the real executive against it
# in lockstep on a one-piece plan (DONE). About 15 s.
TESTS     += tests/bench/test_servo_peer.sh
