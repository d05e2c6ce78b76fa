# Smoke test of the benchmark harness (make bench, bench/): one formation, one
# seed, sub-second durations, no VM (end to end: one native replay over a
# socketpair, a few seconds; the executive's loop: one 2 s real-time replay per
# rate, stopped by SIGINT, and one lockstep replay). It checks that every stage
# still produces well-formed output (OMPL log read back by OMPL's own parser,
# the executive's --latency-out histograms that add up, the heap-call counter
# alloc_count.so on the real executive and its positive control alloc_probe);
# it asserts no timing.
TESTS     += tests/bench/test_bench_smoke.sh
TEST_DEPS += $(BUILD)/bench/exec_bench $(BUILD)/bench/sim_bench $(BUILD)/bench/ompl_status_names \
             $(BUILD)/bench/alloc_count.so $(BUILD)/bench/alloc_probe $(BUILD)/bench/link_cost $(VIZ_VENV_STAMP)
