/* The executive's fixed-rate loop: one code path for real time (paced by
 * CLOCK_MONOTONIC with clock_nanosleep TIMER_ABSTIME) and lockstep (paced by
 * the sim's feedback to each SYNC). Each tick: feedback in, operator command,
 * supervision (supervise.c), exec_core_tick (advance, compute, limit layer),
 * setpoints and SYNC out, heartbeat, telemetry, flight recorder.
 * Nothing slow runs in a tick: what the loop has to say goes into a fixed
 * list of notes printed after the loop, and at a fault the flight recorder
 * stops taking ticks and is written after the loop (after the hold).
 * All state is one static context, taken before the loop starts. */
#include "run.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "can_io.h"
#include "endcheck.h"
#include "exec_core.h"
#include "exec_limits.h"
#include "io/atomic_file.h"
#include "latency.h"
#include "lcm_io.h"
#include "plan_load.h"
#include "recorder.h"
#include "sig/sig_stop.h"
#include "supervise.h"

#include "run_internal.h"

static run_ctx_t g_run;   /* large: static storage, taken before the loop, never freed */

static void ts_from_ns(int64_t ns, struct timespec *ts)
{
    ts->tv_sec = (time_t)(ns / 1000000000LL);
    ts->tv_nsec = (long)(ns % 1000000000LL);
}

/* A line for after the loop (formatting only: no I/O in the tick). */
static void note(run_ctx_t *c, FILE *stream, const char *fmt, ...)
{
    if (c->num_notes >= RUN_NOTES_MAX) {
        c->notes_dropped++;
        return;
    }
    run_note_t *n = &c->notes[c->num_notes++];
    n->stream = stream;
    n->fault = 0;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(n->text, sizeof n->text, fmt, ap);
    va_end(ap);
}

static void note_fault(run_ctx_t *c)
{
    if (c->num_notes >= RUN_NOTES_MAX) c->num_notes = RUN_NOTES_MAX - 1;   /* a fault is never dropped */
    run_note_t *n = &c->notes[c->num_notes++];
    n->stream = stderr;
    n->fault = 1;
    n->state = c->core.fsm.state;
    snprintf(n->text, sizeof n->text, "%s", c->core.fault_text);
}

static uint8_t node_state_of(fsm_state_t s)
{
    switch (s) {
    case FSM_INIT: return UR5E_CAN_STATE_BOOT;
    case FSM_READY:
    case FSM_DONE: return UR5E_CAN_STATE_READY;
    case FSM_RUNNING: return UR5E_CAN_STATE_OPERATIONAL;
    case FSM_PAUSED: return UR5E_CAN_STATE_HOLD;
    case FSM_FAULT: return UR5E_CAN_STATE_FAULT;
    case FSM_ESTOP: return UR5E_CAN_STATE_ESTOP;
    default: return UR5E_CAN_STATE_FAULT;
    }
}

void run_fill_status(run_ctx_t *rc)
{
    const exec_core_t *c = &rc->core;
    const timing_stats_t *ts = &rc->ts;
    ur5e_msgs_executive_status_t *st = &rc->status;
    st->utime = lcm_io_wall_us();
    st->state = (int8_t)c->fsm.state;
    st->timing_mode = rc->opt->lockstep ? UR5E_MSGS_EXECUTIVE_STATUS_T_MODE_LOCKSTEP
                                        : UR5E_MSGS_EXECUTIVE_STATUS_T_MODE_REALTIME;
    st->plan_name = rc->plan_name;
    st->segment_index = c->seg < c->plan->num_segments ? c->seg : c->plan->num_segments - 1;
    st->segment_count = c->plan->num_segments;
    st->segment_kind = lcm_io_segment_kind(c);
    st->segment_progress = exec_core_segment_progress(c);
    st->plan_progress = exec_core_plan_progress(c);
    st->tracking_error_pos = c->tracking_pos_m;
    st->tracking_error_rot = c->tracking_rot_rad;
    st->tracking_error_pos_max = c->tracking_pos_max_m;
    st->tracking_error_rot_max = c->tracking_rot_max_rad;
    st->period_us = (int32_t)lround(1e6 / rc->opt->rate_hz);
    st->wake_latency_min_us = ts->lat_n ? ts->lat_min_us : 0.0;
    st->wake_latency_mean_us = ts->lat_n ? ts->lat_sum_us / (double)ts->lat_n : 0.0;
    st->wake_latency_max_us = ts->lat_n ? ts->lat_max_us : 0.0;
    st->missed_deadlines = ts->missed_deadlines;
    st->tick_count = c->tick;
    st->can_rx_frames = rc->can.rx_frames;
    st->can_rx_rejected = rc->can.rx_rejected;
    st->can_tx_frames = rc->can.tx_frames;
    st->feedback_missing_ticks = rc->sup.feedback_missing_ticks;
    st->fault_code = c->fault_code;
    st->fault_emcy_code = c->fault_emcy_code;
    st->fault_node = (int8_t)c->fault_node;
    st->fault_text = rc->fault_text;
    st->contact_detection = (int8_t)rc->contact.detection;
}

static void add_latency(run_ctx_t *c, int64_t v_ns)
{
    const double us = (double)v_ns / 1000.0;
    hist_add(&c->lat.lat, v_ns);
    if (us < c->ts.lat_min_us) c->ts.lat_min_us = us;
    if (us > c->ts.lat_max_us) c->ts.lat_max_us = us;
    c->ts.lat_sum_us += us;
    c->ts.lat_n++;
}

static void send_heartbeat(run_ctx_t *c, int64_t now_ns)
{
    uint16_t rej = c->can.rx_rejected > 65535 ? 65535 : (uint16_t)c->can.rx_rejected;
    c->last_hb_state = node_state_of(c->core.fsm.state);
    if (can_io_send_heartbeat(&c->can, c->last_hb_state, c->hb_seq++, rej) != 0) c->io_failed = 1;
    c->last_hb_ns = now_ns;
}

static void apply_fault(run_ctx_t *c, const sup_fault_t *f)
{
    exec_core_fault(&c->core, f->code, f->emcy_code, f->node, "%s", f->text);
}

/* 1, real time: sleep to the next deadline. A sleep a signal ended early is
 * no scheduled wake-up: counted apart, in neither the histogram nor the
 * summary line's min/mean/max. */
static void wait_clock(run_ctx_t *c)
{
    c->deadline_ns += c->period_ns;
    struct timespec dl;
    ts_from_ns(c->deadline_ns, &dl);
    int s;
    while ((s = clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &dl, NULL)) == EINTR && !sig_stop_received) {
    }
    if (s != 0 && s != EINTR) {
        note(c, stderr, "executive: clock_nanosleep: %s", strerror(s));
        c->io_failed = 1;
    }
    const int64_t woke_ns = can_io_now_ns();
    if (s == 0) add_latency(c, woke_ns - c->deadline_ns);
    else c->lat.sleeps_interrupted++;
}

/* 1, lockstep: wait for the complete feedback to the last SYNC, in slices so
 * that our heartbeat keeps going out while the sim computes (the nodes judge
 * it by their wall clocks). Before the nodes are up a SYNC may go unanswered:
 * the next one follows after EXEC_LOCKSTEP_STARTUP_RETRY_MS, never faster (a
 * backlog of unanswered SYNCs would make the sim lag behind by as many ticks). */
static void wait_feedback(run_ctx_t *c)
{
    const int64_t t0 = can_io_now_ns();
    const uint16_t sync = (uint16_t)(c->counter - 1);
    const int timeout_ms = supervise_feedback_wait_ms(&c->sup, fsm_is_terminal(c->core.fsm.state));
    int w = 1;
    for (int64_t waited_ms = 0; waited_ms < timeout_ms;) {
        int slice = timeout_ms - (int)waited_ms < 20 ? timeout_ms - (int)waited_ms : 20;
        w = can_io_wait_feedback(&c->can, sync, slice);
        if (w != 1) break;
        int64_t t_now = can_io_now_ns();
        if (t_now - c->last_hb_ns >= 1000000000LL / UR5E_CAN_HEARTBEAT_RATE_HZ) send_heartbeat(c, t_now);
        waited_ms = (t_now - t0) / 1000000LL;
    }
    if (w < 0) c->io_failed = 1;
    const int64_t fb_ns = can_io_now_ns();
    sup_fault_t f;
    if (supervise_feedback_waited(&c->sup, w == 1, sync, fsm_is_terminal(c->core.fsm.state), &f)) apply_fault(c, &f);
    if (c->sup.started) add_latency(c, fb_ns - t0);
}

/* 2. Everything queued on the bus and on LCM; signals and I/O failures. */
static exec_cmd_t take_inputs(run_ctx_t *c, int64_t now_ns)
{
    if (can_io_poll(&c->can, 0) < 0) c->io_failed = 1;
    const int64_t can_rx_end_ns = can_io_now_ns();
    hist_add(&c->lat.phase[PHASE_CAN_RX], can_rx_end_ns - now_ns);
    if (lcm_io_poll(&c->lcm) < 0) c->io_failed = 1;
    hist_add(&c->lat.phase[PHASE_LCM_RX], can_io_now_ns() - can_rx_end_ns);
    exec_cmd_t cmd = lcm_io_take_command(&c->lcm);
    if (c->lcm.live_count != c->obs_seen) {   /* the latest observation, for the corrections */
        c->obs_seen = c->lcm.live_count;
        exec_core_observe(&c->core, &c->lcm.live);
    }
    if (sig_stop_received && !fsm_is_terminal(c->core.fsm.state))
        exec_core_fault(&c->core, EXEC_FAULT_SIGNAL, 0, 0, "stopped by signal %d", (int)sig_stop_received);
    if (c->io_failed && !fsm_is_terminal(c->core.fsm.state))
        exec_core_fault(&c->core, EXEC_FAULT_CAN_IO, 0, 0, "CAN/LCM I/O failed: %s",
                        c->can.first_error[0] ? c->can.first_error : "LCM (see the message above)");
    return cmd;
}

/* 3 and 4. Feedback and node supervision; start-up: nodes READY and the
 * first feedback -> READY -> RUNNING. */
static void supervise_tick(run_ctx_t *c, int64_t now_ns)
{
    sup_fault_t f;
    can_io_take_feedback(&c->can, &c->fb);
    if (supervise_nodes(&c->sup, now_ns, c->can.nodes, c->can.emcy_pending ? &c->can.emcy : NULL, &f))
        apply_fault(c, &f);
    c->can.emcy_pending = 0;
    if (supervise_feedback(&c->sup, c->fb.fresh, fsm_is_terminal(c->core.fsm.state), &f)) apply_fault(c, &f);
    if (supervise_contact(&c->contact, &c->fb, c->core.held_piece, supervise_contact_judged(&c->core), &f))
        apply_fault(c, &f);
    if (supervise_contact_efforts(&c->contact, c->sup.started))
        note(c, stderr,
             "executive: contact detection OFF: the arm node sent no joint efforts (ARM_FB_EFF) in %g s after "
             "start-up; no CONTACT fault can be raised in this run",
             EXEC_CONTACT_NO_EFFORT_S);
    if (c->sup.started || c->core.fsm.state != FSM_INIT) return;
    switch (supervise_arm_model(&c->sup, now_ns, c->can.arm_model_code, wpf_plan_model(&c->plan), &f)) {
    case SUP_START_WAIT: return;
    case SUP_START_TIMEOUT:
        note(c, stderr, "executive: %s", f.text);
        apply_fault(c, &f);   /* INIT -> FAULT: nothing was commanded, nothing to hold */
        return;
    default: break;
    }
    char why[128];
    switch (supervise_startup(&c->sup, now_ns, c->can.nodes, c->fb.valid, &f, why, sizeof why)) {
    case SUP_START_GO:
        if (exec_core_ready(&c->core, &c->fb) == 0 && exec_core_start(&c->core) == 0 &&
            can_io_send_nmt(&c->can, UR5E_CAN_NMT_START, UR5E_CAN_NODE_ALL) != 0)
            c->io_failed = 1;
        break;
    case SUP_START_TIMEOUT:
        note(c, stderr, "executive: start-up timeout after %g s: %s", EXEC_STARTUP_TIMEOUT_S, why);
        apply_fault(c, &f);
        break;
    default: break;
    }
}

/* 5. Compute, limit, send. Returns 1 when there was a setpoint to send. */
static int compute_and_send(run_ctx_t *c, int64_t now_ns, exec_cmd_t cmd)
{
    const int tick_kind = latency_tick_kind(&c->core);
    c->core.counter = c->counter;
    const fsm_state_t state_before = c->core.fsm.state;
    const int64_t core_start_ns = can_io_now_ns();
    const int have_sp = exec_core_tick(&c->core, &c->fb, cmd, &c->sp) == 0;
    hist_add(&c->lat.phase[PHASE_CORE], can_io_now_ns() - core_start_ns);
    if (cmd != EXEC_CMD_NONE && c->num_notes < RUN_NOTES_FOR_COMMANDS) {
        static const char *const cmd_names[] = {"none", "pause", "resume", "abort", "estop"};
        note(c, stdout, "executive: command %s from '%s' at tick %ld: %s -> %s", cmd_names[cmd],
             c->lcm.pending_sender, c->core.tick, fsm_state_name(state_before), fsm_state_name(c->core.fsm.state));
    } else if (cmd != EXEC_CMD_NONE) {
        c->notes_dropped++;
    }
    if (c->core.fault_new) {
        c->core.fault_new = 0;
        c->recorder_frozen = 1;   /* the file, written after the loop, ends at the fault */
        snprintf(c->fault_text, sizeof c->fault_text, "%s", c->core.fault_text);
        note_fault(c);
        uint16_t code = c->core.fsm.state == FSM_ESTOP ? UR5E_CAN_EMCY_ESTOP : UR5E_CAN_EMCY_SOFTWARE;
        if (can_io_send_emcy(&c->can, code, node_state_of(c->core.fsm.state), c->counter,
                             (uint16_t)c->core.fault_code) != 0 ||
            can_io_send_nmt(&c->can, UR5E_CAN_NMT_HOLD, UR5E_CAN_NODE_ALL) != 0)
            c->io_failed = 1;
    }
    const int64_t can_tx_start_ns = can_io_now_ns();
    if (have_sp && can_io_send_setpoint(&c->can, &c->sp, c->counter) != 0) c->io_failed = 1;
    if (can_io_send_sync(&c->can, c->counter) != 0) c->io_failed = 1;
    const int64_t sent_ns = can_io_now_ns();
    hist_add(&c->lat.phase[PHASE_CAN_TX], sent_ns - can_tx_start_ns);
    hist_add(&c->lat.compute[tick_kind], sent_ns - now_ns);
    c->counter++;
    c->sent_sync = 1;
    return have_sp;
}

/* 6. Heartbeat (wall clock, 10 Hz, and at once on every change of the node
 * state, so the nodes see the end of the plan before the executive leaves),
 * flight recorder, telemetry, the deadline. */
static void heartbeat_and_telemetry(run_ctx_t *c, int64_t now_ns, int have_sp, int64_t t_start_ns)
{
    if (now_ns - c->last_hb_ns >= 1000000000LL / UR5E_CAN_HEARTBEAT_RATE_HZ ||
        node_state_of(c->core.fsm.state) != c->last_hb_state)
        send_heartbeat(c, now_ns);
    if (!c->recorder_frozen) {
        recorder_entry_t re = {.tick = c->core.tick,
                               .t_ns = now_ns - t_start_ns,
                               .state = (int8_t)c->core.fsm.state,
                               .segment = (int16_t)c->core.seg,
                               .fb_counter = c->fb.counter,
                               .fb_fresh = (uint8_t)c->fb.fresh,
                               .grip_status = c->fb.grip_status,
                               .grip_width_cmd_m = c->sp.grip_width_m,
                               .grip_width_m = c->fb.grip_width_m,
                               .tracking_pos_m = c->core.tracking_pos_m,
                               .tracking_rot_rad = c->core.tracking_rot_rad};
        memcpy(re.q_cmd_rad, c->sp.q_rad, sizeof re.q_cmd_rad);
        memcpy(re.qd_cmd_rad_s, c->sp.qd_rad_s, sizeof re.qd_cmd_rad_s);
        memcpy(re.q_meas_rad, c->fb.q_rad, sizeof re.q_meas_rad);
        recorder_push(&c->recorder, &re);
    }
    const int64_t telemetry_start_ns = can_io_now_ns();
    if (c->core.fsm.state != c->last_state || c->core.tick % c->status_every == 0) {
        run_fill_status(c);
        (void)lcm_io_publish_status(&c->lcm, &c->status);   /* counted in publish_errors */
        c->last_state = c->core.fsm.state;
    }
    if (have_sp && c->core.tick % c->opt->telemetry_every == 0) {
        lcm_io_fill_joint_state(&c->jstate, &c->sp, &c->fb, c->core.tick);
        (void)lcm_io_publish_joint_state(&c->lcm, &c->jstate);
    }
    const int64_t work_end_ns = can_io_now_ns();
    hist_add(&c->lat.phase[PHASE_TELEMETRY], work_end_ns - telemetry_start_ns);
    hist_add(&c->lat.work, work_end_ns - now_ns);
    if (!c->opt->lockstep && work_end_ns > c->deadline_ns + c->period_ns) {
        c->ts.missed_deadlines++;
        /* Do not try to catch up with a burst of ticks: restart the schedule from now. */
        c->deadline_ns = can_io_now_ns();
    }
}

/* 7. After DONE / FAULT / ESTOP: DONE leaves at once (the arm is at rest at
 * the plan's end). FAULT / ESTOP keep sending the decelerating hold until the
 * measured arm is at rest (bounded); a sim that stopped answering cannot be
 * held through the bus: then only until the commanded hold is at zero
 * velocity. Before start-up (a signal, an emergency or an I/O failure while
 * waiting for the nodes) nothing was commanded and there is no measured state
 * to hold (exec_core_tick sends nothing in INIT). Returns 1 to leave. */
static int loop_done(run_ctx_t *c)
{
    const exec_core_t *k = &c->core;
    if (!fsm_is_terminal(k->fsm.state)) return 0;
    if (k->fsm.state == FSM_DONE) {
        note(c, stdout, "executive: DONE after %ld ticks (%.3f s of plan time)", k->tick, (double)k->tick * c->dt);
        c->done_us = lcm_io_wall_us();   /* for the end-of-run check after the loop */
        return 1;
    }
    if (!c->sup.started) {
        note(c, stdout, "executive: %s before start-up: nothing to hold", fsm_state_name(k->fsm.state));
        return 1;
    }
    c->terminal_ticks++;
    exec_hold_state_t hold = exec_core_hold_state(k);
    if (hold == EXEC_HOLD_AT_REST || hold == EXEC_HOLD_TIMEOUT || (c->sup.sim_silent && hold == EXEC_HOLD_SETTLING)) {
        note(c, stdout, "executive: hold %s after %ld hold ticks (measured speed %.4f rad/s, rest below %g rad/s)",
             hold == EXEC_HOLD_AT_REST   ? "at rest"
             : hold == EXEC_HOLD_TIMEOUT ? "NOT at rest: gave up (EXEC_HOLD_MAX_TICKS)"
                                         : "commanded at rest, the sim stopped answering",
             k->hold_ticks, k->meas_speed_rad_s, EXEC_REST_QD_RAD_S);
        return 1;
    }
    return c->io_failed && c->terminal_ticks > 2;   /* the bus is gone: holding is the nodes' job now */
}

static void run_loop(run_ctx_t *c)
{
    const int64_t t_start_ns = can_io_now_ns();
    supervise_init(&c->sup, c->opt->lockstep, c->opt->heartbeat_timeout_ms, c->opt->feedback_timeout_ms,
                   c->period_ns, t_start_ns);
    if (supervise_contact_init(&c->contact, wpf_plan_model(c->core.plan), c->dt) != 0)
        c->io_failed = 1;   /* cannot fail: the plan's model was checked at load */
    c->deadline_ns = t_start_ns;
    for (;;) {
        /* 1. Wait for the tick: the clock (real time) or the feedback to the last SYNC (lockstep). */
        if (!c->opt->lockstep) wait_clock(c);
        else if (c->sent_sync) wait_feedback(c);
        const int64_t now_ns = can_io_now_ns();
        const exec_cmd_t cmd = take_inputs(c, now_ns);
        supervise_tick(c, now_ns);
        const int have_sp = compute_and_send(c, now_ns, cmd);
        heartbeat_and_telemetry(c, now_ns, have_sp, t_start_ns);
        if (loop_done(c)) break;
    }
}

/* Plan parse + validation (what --check runs). Returns EXEC_EXIT_DONE or
 * EXEC_EXIT_BAD_INPUT (the reason on stderr as PLAN:LINE:COL: why). */
static int load_plan(run_ctx_t *c, const char *path, double rate_hz, double speed_scale)
{
    wpf_error_t err;
    int rc = plan_load(path, &c->plan, &err);
    if (rc == WPF_OK && exec_core_init_scaled(&c->core, &c->plan, &c->traj, 1.0 / rate_hz, speed_scale, &err) != 0)
        rc = WPF_ESYNTAX;
    if (rc == WPF_OK) return EXEC_EXIT_DONE;
    if (err.line > 0) fprintf(stderr, "%s:%d:%d: %s\n", path, err.line, err.col, err.msg);
    else fprintf(stderr, "%s: %s\n", path, err.msg);
    return EXEC_EXIT_BAD_INPUT;
}

int check_executive(const char *path, double rate_hz, const char *timing_json)
{
    run_ctx_t *c = &g_run;
    if (load_plan(c, path, rate_hz, 1.0) != EXEC_EXIT_DONE) return EXEC_EXIT_BAD_INPUT;
    wpf_error_t err;
    if (traj_plan_trapezoids(&c->plan, &c->traj, &err) != 0) {   /* the comparison figure only */
        fprintf(stderr, "%s:%d:%d: %s\n", path, err.line, err.col, err.msg);
        return EXEC_EXIT_BAD_INPUT;
    }
    char summary[256];
    plan_summary(&c->plan, summary, sizeof summary);
    printf("%s: valid: %s; joint motion %.3f s\n", path, summary, c->traj.joint_duration_s);
    double motion_s, old_s;
    traj_totals(&c->traj, &c->plan, &motion_s, &old_s);
    const double grips_s = traj_grip_estimate(&c->traj, &c->plan);
    printf("predicted robot time: %.3f s (motion %.3f s, grips %.3f s estimated); trapezoid per waypoint: %.3f s\n",
           motion_s + grips_s, motion_s, grips_s, old_s + grips_s);
    if (timing_json != NULL) {
        static char buf[WPF_MAX_SEGMENTS * 320 + 512];
        size_t len = 0;
        char msg[ATOMIC_FILE_MSG_LEN];
        if (traj_timing_json(&c->traj, &c->plan, buf, sizeof buf, &len) != 0) {
            fprintf(stderr, "executive: --timing-json: the timing does not fit the buffer\n");
            return EXEC_EXIT_BAD_INPUT;
        }
        if (atomic_file_write_all(timing_json, buf, len, 0, msg, sizeof msg) != 0) {
            fprintf(stderr, "executive: --timing-json: %s\n", msg);
            return EXEC_EXIT_BAD_INPUT;
        }
    }
    return EXEC_EXIT_DONE;
}

/* Everything the loop needs, before it starts. */
static void loop_state_init(run_ctx_t *c)
{
    const run_options_t *opt = c->opt;
    recorder_init(&c->recorder);
    c->recorder_frozen = 0;
    snprintf(c->plan_name, sizeof c->plan_name, "%s", c->plan.scene[0] ? c->plan.scene : opt->plan_path);
    c->fault_text[0] = '\0';
    memset(&c->status, 0, sizeof c->status);
    memset(&c->jstate, 0, sizeof c->jstate);
    c->ts = (timing_stats_t){.lat_min_us = INFINITY};
    c->period_ns = (int64_t)llround(1e9 / opt->rate_hz);
    const int every = (int)ceil(EXEC_STATUS_PERIOD_S * opt->rate_hz - 1e-9);
    c->status_every = every > 0 ? every : 1;
    c->last_hb_ns = 0;
    c->last_hb_state = 0xFF;
    c->hb_seq = 0;
    c->counter = 0;
    c->sent_sync = c->terminal_ticks = c->io_failed = 0;
    c->last_state = c->core.fsm.state;
    memset(&c->fb, 0, sizeof c->fb);
    memset(&c->sp, 0, sizeof c->sp);
    c->num_notes = c->notes_dropped = 0;
}

/* PIECE_OBSERVATIONS in the loop: subscribed before it; in real time the
 * first message is waited for here (liblcm allocates its handler list at a
 * channel's first message). In lockstep the sim publishes only once the loop
 * steps it: that first message comes in an INIT tick, before any motion. */
static int observe_setup(run_ctx_t *c)
{
    if (lcm_io_subscribe_observations(&c->lcm) != 0) return -1;
    c->obs_seen = 0;
    if (c->opt->lockstep) return 0;
    const int64_t until_us = lcm_io_wall_us() + (int64_t)(EXEC_OBS_PRIME_WAIT_S * 1e6);
    while (c->lcm.live_count == 0 && lcm_io_wall_us() < until_us)
        if (lcm_io_wait(&c->lcm, 20) != 0) return -1;
    return 0;
}

int run_executive(const run_options_t *opt)
{
    run_ctx_t *c = &g_run;
    c->opt = opt;
    c->can.fd = -1;
    c->lcm.lcm = NULL;
    c->cpu_latency_fd = -1;
    c->rt_active = 0;
    c->dt = 1.0 / opt->rate_hz;
    if (load_plan(c, opt->plan_path, opt->rate_hz, opt->speed_scale) != EXEC_EXIT_DONE) return EXEC_EXIT_BAD_INPUT;
    char summary[256];
    plan_summary(&c->plan, summary, sizeof summary);
    printf("executive: plan %s: %s; joint motion %.2f s\n", opt->plan_path, summary, c->traj.joint_duration_s);
    if (latency_out_open(&c->lat_out, opt->latency_out_path) != 0) return EXEC_EXIT_FAULT;
    latency_init(&c->lat);

    /* One way out for set-up failures and the end of the run. SCHED_FIFO
     * first at the helpers' priority: liblcm starts its receive thread in
     * lcm_io_open (lcm_subscribe), and that thread inherits the policy and
     * priority of this one. Then the loop's thread alone goes up to
     * RT_FIFO_PRIORITY, so that the receive thread, woken by every LCM
     * datagram, never holds up a tick (rt.h). SIGPIPE ignored: a write to an
     * fd: link whose peer has left fails with EPIPE (reported, then the usual
     * bus-loss path) instead of killing us. */
    int ran = 0;
    if (rt_setup(opt->rt_mode, RT_HELPER_FIFO_PRIORITY, &c->rt_active) != 0) goto out;
    if (rt_hold_cpu_latency(opt->rt_mode, &c->cpu_latency_fd) != 0) goto out;
    if (can_io_open(&c->can, opt->can_ifname) != 0) goto out;
    if (opt->no_lcm) memset(&c->lcm, 0, sizeof c->lcm);
    else if (lcm_io_open(&c->lcm, opt->lcm_url) != 0) goto out;
    if (!opt->no_lcm && opt->observe && observe_setup(c) != 0) goto out;
    if (rt_set_priority(opt->rt_mode, RT_FIFO_PRIORITY) != 0) goto out;
    if (sig_stop_install(SIG_STOP_IGNORE_SIGPIPE) != 0) {
        fprintf(stderr, "executive: sigaction: %s\n", strerror(errno));
        goto out;
    }
    printf("executive: %s on %s at %.0f Hz, speed scale %g, real-time priority %s, %s %d us %s\n",
           opt->lockstep ? "lockstep" : "real time", opt->can_ifname, opt->rate_hz, opt->speed_scale,
           c->rt_active ? "active" : "off", RT_CPU_DMA_LATENCY_PATH, RT_CPU_DMA_LATENCY_US,
           c->cpu_latency_fd >= 0 ? "held" : "not held");
    fflush(stdout);
    loop_state_init(c);
    run_loop(c);
    run_report(c);
    const int verdict = run_end_check(c);
    ran = 1;
out:
    lcm_io_close(&c->lcm);
    can_io_close(&c->can);
    const int cpu_latency_held = c->cpu_latency_fd >= 0;
    rt_release_cpu_latency(&c->cpu_latency_fd);
    if (!ran) {
        latency_out_discard(&c->lat_out);
        return EXEC_EXIT_FAULT;
    }
    const latency_run_info_t info = {.plan_path = opt->plan_path,
                                     .scene = c->plan.scene,
                                     .final_state = fsm_state_name(c->core.fsm.state),
                                     .lockstep = opt->lockstep,
                                     .rt_active = c->rt_active,
                                     .cpu_latency_held = cpu_latency_held,
                                     .fault_code = c->core.fault_code,
                                     .rate_hz = opt->rate_hz,
                                     .period_ns = c->period_ns,
                                     .ticks = c->core.tick,
                                     .missed_deadlines = c->ts.missed_deadlines,
                                     .feedback_missing_ticks = c->sup.feedback_missing_ticks};
    const int lat_rc = latency_out_write(&c->lat_out, &c->lat, &info);
    switch (c->core.fsm.state) {
    case FSM_DONE:
        if (c->core.fault_code != EXEC_FAULT_NONE || lat_rc != 0) return EXEC_EXIT_FAULT;
        return verdict;
    case FSM_ESTOP: return EXEC_EXIT_ESTOP;
    default: return EXEC_EXIT_FAULT;
    }
}
