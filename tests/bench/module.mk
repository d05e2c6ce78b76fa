# Smoke test of the benchmark harness (make bench, bench/): one formation, one
# seed, sub-second durations, no VM (end to end: one native replay over a
# socketpair, a few seconds). It checks that every stage still produces
# well-formed output (OMPL log read back by OMPL's own parser, histograms that
# add up, the allocation counter's positive control); it asserts no timing.
TESTS     += tests/bench/test_bench_smoke.sh
TEST_DEPS += $(BUILD)/bench/exec_bench $(BUILD)/bench/sim_bench $(BUILD)/bench/ompl_status_names $(VIZ_VENV_STAMP)
