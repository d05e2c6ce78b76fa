# Executive unit tests (no bus): time parameterisation, Jacobian controller,
# state machine, core ticks (limits, pause/resume, faults, recorder), the
# supervision rules (heartbeats, feedback, start-up, EMCY), and zero
# heap allocations in the loop (malloc interposed in that test program),
# the corrections from PIECE_OBSERVATIONS (test_observe), the effort samples
# assembled from their CAN triples (test_can_io).
EXEC_TEST_NAMES := test_traj test_stream_plan test_jctrl test_fsm test_core test_noheap test_lcm_io test_verify test_supervise test_observe test_contact test_can_io
EXEC_TEST_BINS  := $(patsubst %,$(BUILD)/tests/executive/%,$(EXEC_TEST_NAMES))

$(call objs,$(patsubst %,tests/executive/%.c,$(EXEC_TEST_NAMES))): EXTRA_CPPFLAGS := -Iexecutive
$(call objs,$(patsubst %,tests/executive/%.c,$(EXEC_TEST_NAMES))): EXTRA_CFLAGS := $(call pc_cflags,lcm)
$(call objs,$(patsubst %,tests/executive/%.c,$(EXEC_TEST_NAMES))): | $(LCM_GEN_STAMP)

$(BUILD)/tests/executive/%: $(OBJ)/tests/executive/%.c.o $(EXEC_LINK_LIBS)
	@mkdir -p $(dir $@)
	$(CC) $(LDSAN) -o $@ $^ $(call pc_libs,lcm) -lm

TESTS     += $(filter-out %/test_lcm_io,$(EXEC_TEST_BINS)) tests/executive/lcm_io.sh
TEST_DEPS += $(EXEC_TEST_BINS)

# The real executive's threads as the kernel schedules them: the loop at
# SCHED_FIFO RT_FIFO_PRIORITY, liblcm's receive thread below it (rt.h), all
# SCHED_OTHER with --realtime-priority off (LCM in a private netns).
TESTS     += tests/executive/test_rt_threads.py
# Contact detection in native replays (a clean one, an obstacle, a pushed piece, perturbed starts).
TESTS     += tests/executive/test_contact_replay.sh
# The end-of-run check in native replays (PIECE_OBSERVATIONS from the real sim, a knocked piece).
TESTS     += tests/executive/test_endcheck.sh
# Observations in the loop in native replays: a moved piece corrected, the bound, the noise option.
TESTS     += tests/executive/test_observe_replay.sh
# the Python judge of a replay (tools/pylib/assembly_verdict.py) uses exec_limits.h's bound
TESTS     += tests/executive/test_verdict_bound.py
TEST_DEPS += $(BIN)/sim $(HIL_PLANGEN) $(BUILD)/bench/servo_peer
TEST_DEPS += $(BIN)/executive
