/* The executive's per-tick logic (see exec_core.h). */
#include "exec_core.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "can/ur5e_can.h"
#include "exec_limits.h"
#include "kin/gripper.h"

/* Zero-duration segments (events) finished per tick at most: keeps the tick bounded. */
#define EXEC_MAX_SEGMENT_STEPS_PER_TICK 8
/* A fault from the tracking error (the 1 mm bound is asserted by the tests;
 * this is where motion must stop). */
#define EXEC_TRACKING_FAULT_M   5e-3
#define EXEC_TRACKING_FAULT_RAD 0.05

typedef enum { STEP_CONTINUE, STEP_DONE, STEP_DONE_NO_OUTPUT, STEP_FAULT } step_result_t;

void exec_core_fault(exec_core_t *c, int code, int emcy_code, int node, const char *fmt, ...)
{
    fsm_event_t ev = code == EXEC_FAULT_ESTOP_COMMAND ? FSM_EV_ESTOP
                     : code == EXEC_FAULT_ABORT        ? FSM_EV_ABORT
                                                       : FSM_EV_FAULT;
    /* After DONE the motion is over: only an e-stop still changes anything. */
    if (c->fsm.state == FSM_DONE && ev != FSM_EV_ESTOP) return;
    int was_terminal = c->fsm.state == FSM_FAULT || c->fsm.state == FSM_ESTOP;
    (void)fsm_event(&c->fsm, ev);   /* refused only when already terminal (or from DONE) */
    if (was_terminal && c->fault_code != EXEC_FAULT_NONE) {
        /* Keep the first reason; an e-stop in FAULT still moves the state to ESTOP. */
        return;
    }
    c->fault_code = code;
    c->fault_emcy_code = emcy_code;
    c->fault_node = node;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(c->fault_text, sizeof c->fault_text, fmt, ap);
    va_end(ap);
    c->fault_new = 1;
}

int exec_core_ready(exec_core_t *c, const exec_feedback_t *fb)
{
    if (c->fsm.state != FSM_INIT) return -1;
    double dmax = 0.0;
    int jmax = 0;
    for (int j = 0; j < UR5E_DOF; j++) {
        double d = fabs(fb->q_rad[j] - c->plan->home_rad[j]);
        if (!(d <= dmax)) {
            dmax = d;
            jmax = j;
        }
    }
    /* The measured state becomes the first setpoint: no jump at the start. */
    memcpy(c->sp.q_rad, fb->q_rad, sizeof c->sp.q_rad);
    memset(c->sp.qd_rad_s, 0, sizeof c->sp.qd_rad_s);
    c->sp.grip_width_m = fb->grip_width_m;
    c->sp.grip_rotation_rad = fb->grip_rotation_rad;
    c->sp.grip_force_n = EXEC_GRIP_FORCE_N;
    c->have_sp = 1;
    if (!(dmax <= EXEC_HOME_TOL_RAD)) {
        exec_core_fault(c, EXEC_FAULT_LIMIT, 0, UR5E_CAN_NODE_ARM,
                        "arm not at the plan's home: joint %d is %.6f rad, home %.6f rad (tolerance %g rad)",
                        jmax + 1, fb->q_rad[jmax], c->plan->home_rad[jmax], EXEC_HOME_TOL_RAD);
        return -1;
    }
    return fsm_event(&c->fsm, FSM_EV_READY);
}

int exec_core_start(exec_core_t *c)
{
    if (fsm_event(&c->fsm, FSM_EV_START) != 0) return -1;
    c->seg = 0;
    c->seg_entered = 0;
    return 0;
}

/* ---- segments -------------------------------------------------------------- */

static void enter_segment(exec_core_t *c, const exec_feedback_t *fb)
{
    const wpf_segment_t *s = &c->plan->segments[c->seg];
    c->prof_t = 0.0;
    c->s = 0.0;
    c->ds = 0.0;
    c->stopping = 0;
    c->resume_pending = 0;
    c->settling = 0;
    c->settle_t = 0.0;
    switch (s->kind) {
    case WPF_SEG_JOINT: {
        c->interval = 0;
        c->traj_t = 0.0;
        c->traj_hint = 0;
        /* Start from where the arm is commanded now: when that is not the
         * planned start (home within EXEC_HOME_TOL_RAD, a line's settling),
         * the segment is re-timed from there (bounded, no allocation). */
        const tc_piece_t *p0 = &c->traj->pieces[c->traj->seg[c->seg].first_piece];
        int same = c->traj->seg[c->seg].num_pieces > 0;
        for (int j = 0; j < UR5E_DOF && same; j++) same = p0->p0[j] == c->sp.q_rad[j];
        if (!same && traj_joint_pieces(c->traj, c->plan, c->seg, c->sp.q_rad) != 0)
            exec_core_fault(c, EXEC_FAULT_LIMIT, 0, 0, "segment %d (plan line %d): cannot time the joint segment",
                            c->seg, s->line);
        break;
    }
    case WPF_SEG_LINE: {
        double T0[16], T1[16];
        jctrl_tcp_pose(&c->jc, c->sp.q_rad, T0);
        wpf_line_target(s, T1);
        if (exec_core_obs_line(c, T1) != 0) break;   /* the target moved with the observed piece */
        int rc = line_ref_init(&c->line, T0, T1, s->speed_m_s);
        c->traj_t = 0.0;
        c->traj_hint = 0;
        if (rc != 0 || c->traj->seg[c->seg].num_pieces <= 0)
            exec_core_fault(c, EXEC_FAULT_LIMIT, 0, 0, "segment %d (plan line %d): cannot build the line reference",
                            c->seg, s->line);
        break;
    }
    case WPF_SEG_GRIP:
        c->grip_overlap = wpf_grip_overlaps(c->plan, c->seg, c->held_piece != 0);
        c->sp.grip_width_m = s->width_m;
        c->sp.grip_rotation_rad = s->rotation_rad;
        c->sp.grip_force_n = EXEC_GRIP_FORCE_N;
        c->grip_ticks = 0;
        c->grip_counter = c->counter;
        break;
    case WPF_SEG_PICK:
        c->held_piece = s->piece;
        exec_core_obs_pick_begin(c);
        if (!(fb->grip_status & UR5E_CAN_GRIP_STATUS_STALLED))
            fprintf(stderr, "executive: warning: pick of %c (plan line %d) but the gripper does not report a stall "
                            "on a piece (width %.4f m)\n",
                    s->piece, s->line, fb->grip_width_m);
        break;
    case WPF_SEG_PLACE:
        c->held_piece = 0;
        break;
    }
}

/* Advance the trajectory time by one tick. PAUSE ramps the time rate to 0
 * (the arm stops on its path), RESUME back to 1, each over pause_ramp_s. */
static void advance_time(exec_core_t *c)
{
    const double target = c->fsm.state == FSM_PAUSED ? 0.0 : 1.0;
    /* A ramp runs to its end before the next begins: r' stays continuous. */
    if (target != c->rate_to && c->rate == c->rate_to) {
        c->rate_from = c->rate;
        c->rate_to = target;
        c->rate_t = 0.0;
    }
    const double r_prev = c->rate;
    if (c->rate != c->rate_to) {
        c->rate_t += c->dt;
        const double u = c->rate_t / c->pause_ramp_s;
        c->rate = u >= 1.0 ? c->rate_to : c->rate_from + (c->rate_to - c->rate_from) * tc_shape(0.5, u);
    }
    c->stopping = c->rate < 1.0;
    c->traj_t += 0.5 * (r_prev + c->rate) * c->dt;
}

static const tc_piece_t *seg_pieces(const exec_core_t *c, int *n)
{
    const traj_seg_t *ts = &c->traj->seg[c->seg];
    *n = ts->num_pieces;
    return &c->traj->pieces[ts->first_piece];
}

static step_result_t step_joint(exec_core_t *c, exec_setpoint_t *sp)
{
    const wpf_segment_t *seg = &c->plan->segments[c->seg];
    int n;
    const tc_piece_t *pc = seg_pieces(c, &n);
    advance_time(c);
    const double T = c->traj->seg[c->seg].duration_s;
    if (c->traj_t >= T) {
        /* The end exactly: the last waypoint. */
        memcpy(sp->q_rad, c->plan->waypoints_rad[seg->first_waypoint + seg->num_waypoints - 1], sizeof sp->q_rad);
        c->s = 1.0;
        return c->fsm.state == FSM_RUNNING ? STEP_DONE : STEP_CONTINUE;
    }
    tc_eval(pc, n, UR5E_DOF, c->traj_t, &c->traj_hint, sp->q_rad, NULL, NULL, NULL);
    c->s = T > 0.0 ? c->traj_t / T : 1.0;
    return STEP_CONTINUE;
}

static step_result_t step_line(exec_core_t *c, const exec_feedback_t *fb, exec_setpoint_t *sp)
{
    const wpf_segment_t *seg = &c->plan->segments[c->seg];
    double T_ref[16], twist[6], qd[UR5E_DOF];
    jctrl_info_t info;
    if (c->obs_walk) {
        /* a corrected line is walked with IK first: the arm holds at its start */
        memcpy(sp->q_rad, c->sp.q_rad, sizeof sp->q_rad);
        const int w = exec_core_obs_walk(c);
        if (w < 0) return STEP_FAULT;
        if (w > 0) return STEP_CONTINUE;
    }
    if (c->settling == 2) {
        /* The controller's residual velocity to exact rest along a cubic in
         * velocity (v, a continuous; jerk <= (6 |v0| + 4 T |a0|) / T^2). */
        c->brake_t += c->dt;
        const double T = EXEC_LINE_BRAKE_S, u = c->brake_t / T;
        for (int j = 0; j < UR5E_DOF; j++) {
            double v = u >= 1.0 ? 0.0
                                : c->brake_v0[j] * (2 * u * u * u - 3 * u * u + 1) +
                                      T * c->brake_a0[j] * (u * u * u - 2 * u * u + u);
            sp->q_rad[j] = c->sp.q_rad[j] + v * c->dt;
        }
        return u >= 1.0 ? STEP_DONE : STEP_CONTINUE;
    }
    if (!c->settling) {
        int n;
        const tc_piece_t *pc = seg_pieces(c, &n);
        advance_time(c);
        if (c->traj_t >= c->traj->seg[c->seg].duration_s) {
            c->s = 1.0;
            c->ds = 0.0;
            if (c->fsm.state == FSM_RUNNING) c->settling = 1;
        } else {
            tc_eval(pc, n, 1, c->traj_t, &c->traj_hint, &c->s, &c->ds, NULL, NULL);
            c->ds *= c->rate;   /* d s / d t of the loop, during a pause ramp too */
            if (c->s > 1.0) c->s = 1.0;
        }
    } else {
        c->settle_t += c->dt;
    }
    line_ref_eval(&c->line, c->s, c->ds, T_ref, twist);
    int rc = jctrl_step(&c->jc, fb->q_rad, T_ref, twist, c->sp.qd_rad_s, c->dt, qd, &info);
    c->tracking_pos_m = info.pos_err_m;
    c->tracking_rot_rad = info.rot_err_rad;
    c->sigma_min = info.sigma_min;
    if (info.pos_err_m > c->tracking_pos_max_m) c->tracking_pos_max_m = info.pos_err_m;
    if (info.rot_err_rad > c->tracking_rot_max_rad) c->tracking_rot_max_rad = info.rot_err_rad;
    /* Jerk: the controller limits velocity and acceleration; the change of
     * acceleration per tick is clamped here to the planned jerk of speed
     * scale 1 (per joint, inside the acceleration limit, which the previous
     * tick respected). Not the scaled one: at --speed-scale 0.05 that is F^3
     * = 1/8000 of it, and the feedback could not correct a 5 mm error. */
    for (int j = 0; j < UR5E_DOF && rc == JCTRL_OK; j++) {
        const double jd = EXEC_PLAN_LIMIT_FRACTION * c->limits.qddd_max_rad_s3[j] * c->dt;
        const double amax = c->jc.qdd_max_rad_s2[j];
        double a = (qd[j] - c->sp.qd_rad_s[j]) / c->dt;
        const double lo = c->sp.qdd_rad_s2[j] - jd, hi = c->sp.qdd_rad_s2[j] + jd;
        a = a < lo ? lo : (a > hi ? hi : a);
        a = a < -amax ? -amax : (a > amax ? amax : a);
        qd[j] = c->sp.qd_rad_s[j] + a * c->dt;
    }
    for (int j = 0; j < UR5E_DOF; j++) sp->q_rad[j] = c->sp.q_rad[j] + qd[j] * c->dt;
    if (rc == JCTRL_SINGULAR) {
        exec_core_fault(c, EXEC_FAULT_SINGULARITY, 0, 0,
                        "segment %d (plan line %d): singular configuration on the line at s = %.3f (sigma_min %.4g < "
                        "%g); not passing through it",
                        c->seg, seg->line, c->s, info.sigma_min, c->jc.sigma_singular);
        return STEP_FAULT;
    }
    if (rc != JCTRL_OK) {
        exec_core_fault(c, EXEC_FAULT_LIMIT, 0, 0, "segment %d (plan line %d): controller input not finite", c->seg,
                        seg->line);
        return STEP_FAULT;
    }
    if (info.pos_err_m > EXEC_TRACKING_FAULT_M || info.rot_err_rad > EXEC_TRACKING_FAULT_RAD) {
        exec_core_fault(c, EXEC_FAULT_TRACKING_ERROR, 0, 0,
                        "segment %d (plan line %d): tracking error %.4g m / %.4g rad over the bound %g m / %g rad",
                        c->seg, seg->line, info.pos_err_m, info.rot_err_rad, EXEC_TRACKING_FAULT_M,
                        EXEC_TRACKING_FAULT_RAD);
        return STEP_FAULT;
    }
    if (c->settling && c->fsm.state == FSM_RUNNING) {
        double qd_abs = 0.0;
        for (int j = 0; j < UR5E_DOF; j++)
            if (fabs(qd[j]) > qd_abs) qd_abs = fabs(qd[j]);
        if (info.pos_err_m < EXEC_LINE_SETTLE_POS_M && info.rot_err_rad < EXEC_LINE_SETTLE_ROT_RAD &&
            qd_abs < EXEC_LINE_SETTLE_QD_RAD_S) {
            c->settling = 2;   /* brake the residual velocity (next ticks), then done */
            c->brake_t = 0.0;
            memcpy(c->brake_v0, c->sp.qd_rad_s, sizeof c->brake_v0);
            memcpy(c->brake_a0, c->sp.qdd_rad_s2, sizeof c->brake_a0);
        }
        if (c->settle_t > EXEC_LINE_SETTLE_MAX_S) {
            if (info.pos_err_m <= EXEC_TRACKING_BOUND_M && info.rot_err_rad <= EXEC_TRACKING_BOUND_RAD &&
                qd_abs < 10.0 * EXEC_LINE_SETTLE_QD_RAD_S) {
                c->line_settle_timeouts++;
                c->settling = 2;
                c->brake_t = 0.0;
                memcpy(c->brake_v0, c->sp.qd_rad_s, sizeof c->brake_v0);
                memcpy(c->brake_a0, c->sp.qdd_rad_s2, sizeof c->brake_a0);
                return STEP_CONTINUE;
            }
            exec_core_fault(c, EXEC_FAULT_TRACKING_ERROR, 0, 0,
                            "segment %d (plan line %d): did not settle at the target within %g s (error %.4g m, %.4g "
                            "rad)",
                            c->seg, seg->line, EXEC_LINE_SETTLE_MAX_S, info.pos_err_m, info.rot_err_rad);
            return STEP_FAULT;
        }
    }
    return STEP_CONTINUE;
}

/* The grip commanded (or overlapped) is reached or stalled; STEP_FAULT on a gripper fault or the timeout. */
static step_result_t grip_wait(exec_core_t *c, const exec_feedback_t *fb, const wpf_segment_t *seg);

static step_result_t step_grip(exec_core_t *c, const exec_feedback_t *fb, exec_setpoint_t *sp)
{
    const wpf_segment_t *seg = &c->plan->segments[c->seg];
    if (c->grip_overlap && c->fsm.state == FSM_RUNNING) {
        /* Commanded; the joint transit starts now, the wait is before the next line, grip or event. */
        c->grip_pending = 1;
        c->grip_pending_seg = c->seg;
        return STEP_DONE_NO_OUTPUT;
    }
    memcpy(sp->q_rad, c->sp.q_rad, sizeof sp->q_rad);   /* the arm holds still */
    return grip_wait(c, fb, seg);
}

static step_result_t grip_wait(exec_core_t *c, const exec_feedback_t *fb, const wpf_segment_t *seg)
{
    c->grip_ticks++;
    if (fb->grip_status & UR5E_CAN_GRIP_STATUS_FAULT) {
        exec_core_fault(c, EXEC_FAULT_GRIP, 0, UR5E_CAN_NODE_GRIPPER,
                        "segment %d (plan line %d): gripper reports FAULT", c->seg, seg->line);
        return STEP_FAULT;
    }
    /* Only feedback answering a SYNC at or after the first grip setpoint counts. */
    int current = fb->counter == c->grip_counter || ur5e_can_counter_after(fb->counter, c->grip_counter);
    /* A stall ends a grip only once the pads finished turning (msgs/CAN_PROTOCOL.md section 4). */
    int stalled_turned = (fb->grip_status & UR5E_CAN_GRIP_STATUS_STALLED) &&
                         fabs(fb->grip_rotation_rad - seg->rotation_rad) <= UR5E_CAN_GRIP_ROT_AT_SETPOINT_RAD;
    if (current && ((fb->grip_status & UR5E_CAN_GRIP_STATUS_REACHED) || stalled_turned) &&
        c->fsm.state == FSM_RUNNING)
        return STEP_DONE;
    if ((double)c->grip_ticks * c->dt > EXEC_GRIP_TIMEOUT_S) {
        exec_core_fault(c, EXEC_FAULT_GRIP, 0, UR5E_CAN_NODE_GRIPPER,
                        "segment %d (plan line %d): grip to %.4f m / %.4f rad not reached nor stalled within %g s "
                        "(width %.4f m, rotation %.4f rad, status 0x%02x)",
                        c->seg, seg->line, seg->width_m, seg->rotation_rad, EXEC_GRIP_TIMEOUT_S, fb->grip_width_m,
                        fb->grip_rotation_rad, fb->grip_status);
        return STEP_FAULT;
    }
    return STEP_CONTINUE;
}

/* Hold: decelerate the commanded velocity uniformly (the most loaded joint at
 * its planned acceleration limit), keep the grip. */
static void hold_setpoint(const exec_core_t *c, exec_setpoint_t *sp)
{
    double r = 0.0;
    for (int j = 0; j < UR5E_DOF; j++) {
        const double a = EXEC_PLAN_LIMIT_FRACTION * c->limits.qdd_max_rad_s2[j] * c->dt;
        if (fabs(c->sp.qd_rad_s[j]) / a > r) r = fabs(c->sp.qd_rad_s[j]) / a;
    }
    double keep = r <= 1.0 ? 0.0 : 1.0 - 1.0 / r;
    for (int j = 0; j < UR5E_DOF; j++) sp->q_rad[j] = c->sp.q_rad[j] + keep * c->sp.qd_rad_s[j] * c->dt;
    sp->grip_width_m = c->sp.grip_width_m;
    sp->grip_rotation_rad = c->sp.grip_rotation_rad;
    sp->grip_force_n = c->sp.grip_force_n;
}

/* Run the plan for one tick; fills sp->q_rad (grip fields are preset). */
static void run_plan(exec_core_t *c, const exec_feedback_t *fb, exec_setpoint_t *sp)
{
    int produced = 0;
    for (int k = 0; k < EXEC_MAX_SEGMENT_STEPS_PER_TICK && !produced; k++) {
        if (c->grip_pending && (c->seg >= c->plan->num_segments || c->plan->segments[c->seg].kind != WPF_SEG_JOINT)) {
            /* An overlapped grip must be reached before anything near a piece. */
            memcpy(sp->q_rad, c->sp.q_rad, sizeof sp->q_rad);
            step_result_t g = grip_wait(c, fb, &c->plan->segments[c->grip_pending_seg]);
            if (g == STEP_FAULT) return;
            produced = 1;
            if (g == STEP_DONE) c->grip_pending = 0;
            break;
        }
        if (c->seg >= c->plan->num_segments) break;
        if (!c->seg_entered) {
            enter_segment(c, fb);
            c->seg_entered = 1;
            sp->grip_width_m = c->sp.grip_width_m;
            sp->grip_rotation_rad = c->sp.grip_rotation_rad;
            sp->grip_force_n = c->sp.grip_force_n;
            if (c->fault_code != EXEC_FAULT_NONE) return;
        }
        step_result_t r;
        switch (c->plan->segments[c->seg].kind) {
        case WPF_SEG_JOINT: r = step_joint(c, sp); break;
        case WPF_SEG_LINE: r = step_line(c, fb, sp); break;
        case WPF_SEG_GRIP: r = step_grip(c, fb, sp); break;
        case WPF_SEG_PICK:
            /* no time, unless the in-hand observations are awaited: the arm holds */
            r = exec_core_obs_pick_wait(c, fb) ? STEP_CONTINUE : STEP_DONE_NO_OUTPUT;
            if (r == STEP_CONTINUE) memcpy(sp->q_rad, c->sp.q_rad, sizeof sp->q_rad);
            break;
        default: r = STEP_DONE_NO_OUTPUT; break;   /* events take no time */
        }
        if (r == STEP_FAULT) return;
        if (r != STEP_DONE_NO_OUTPUT) produced = 1;
        /* While PAUSED nothing finishes: the next segment would start moving. */
        if ((r == STEP_DONE || r == STEP_DONE_NO_OUTPUT) && c->fsm.state == FSM_RUNNING) {
            c->seg++;
            c->seg_entered = 0;
        }
    }
    if (!produced) {
        /* Between segments (or paused at a segment boundary): stay. */
        memcpy(sp->q_rad, c->sp.q_rad, sizeof sp->q_rad);
    }
    if (c->seg >= c->plan->num_segments && !c->grip_pending && c->fsm.state == FSM_RUNNING)
        (void)fsm_event(&c->fsm, FSM_EV_FINISHED);
}

/* Measured joint speed of a fresh feedback set: the larger of the velocity
 * frames (25 Hz: may be up to 40 ms old) and the difference to the previous
 * fresh set's positions (every set, quantized by the bus's position step). */
static void update_measured_speed(exec_core_t *c, const exec_feedback_t *fb)
{
    if (!fb->valid || !fb->fresh) return;
    double v = 0.0;
    for (int j = 0; j < UR5E_DOF; j++)
        if (!(fabs(fb->qd_rad_s[j]) <= v)) v = fabs(fb->qd_rad_s[j]);
    uint16_t sets = (uint16_t)(fb->counter - c->meas_counter_prev);
    if (c->have_meas_prev && sets > 0) {
        for (int j = 0; j < UR5E_DOF; j++) {
            double d = fabs(fb->q_rad[j] - c->meas_q_prev_rad[j]) / ((double)sets * c->dt);
            if (!(d <= v)) v = d;   /* NaN propagates: never "at rest" */
        }
    }
    c->meas_speed_rad_s = v;
    memcpy(c->meas_q_prev_rad, fb->q_rad, sizeof c->meas_q_prev_rad);
    c->meas_counter_prev = fb->counter;
    c->have_meas_prev = 1;
}

/* The joint setpoint that was sent with SYNC counter n, or NULL when it is
 * not among the last EXEC_SENT_HISTORY. */
static const double *sent_setpoint(const exec_core_t *c, uint16_t n)
{
    const unsigned k = n % EXEC_SENT_HISTORY;
    return c->sent_valid[k] && c->sent_counter[k] == n ? c->sent_q_rad[k] : NULL;
}

exec_hold_state_t exec_core_hold_state(const exec_core_t *c)
{
    if (c->fsm.state != FSM_FAULT && c->fsm.state != FSM_ESTOP) return EXEC_HOLD_NONE;
    if (c->rest_sets >= EXEC_REST_CONFIRM_SETS) return EXEC_HOLD_AT_REST;
    if (c->hold_ticks >= EXEC_HOLD_MAX_TICKS) return EXEC_HOLD_TIMEOUT;
    for (int j = 0; j < UR5E_DOF; j++)
        if (c->sp.qd_rad_s[j] != 0.0) return EXEC_HOLD_RAMPING;
    return EXEC_HOLD_SETTLING;
}

int exec_core_tick(exec_core_t *c, const exec_feedback_t *fb, exec_cmd_t cmd, exec_setpoint_t *out)
{
    c->tick++;
    update_measured_speed(c, fb);
    switch (cmd) {
    case EXEC_CMD_PAUSE: (void)fsm_event(&c->fsm, FSM_EV_PAUSE); break;
    case EXEC_CMD_RESUME: (void)fsm_event(&c->fsm, FSM_EV_RESUME); break;
    case EXEC_CMD_ABORT:
        if (fsm_next(c->fsm.state, FSM_EV_ABORT) >= 0)
            exec_core_fault(c, EXEC_FAULT_ABORT, 0, 0, "aborted by command");
        break;
    case EXEC_CMD_ESTOP:
        if (c->fsm.state != FSM_ESTOP) exec_core_fault(c, EXEC_FAULT_ESTOP_COMMAND, 0, 0, "e-stop by command");
        break;
    case EXEC_CMD_NONE: break;
    }
    if (!c->have_sp) return -1;   /* INIT: no measured state yet, nothing to send */

    exec_setpoint_t sp = c->sp;
    int moving = c->fsm.state == FSM_RUNNING || c->fsm.state == FSM_PAUSED;
    if (moving) {
        if (!fb->valid) {
            exec_core_fault(c, EXEC_FAULT_FEEDBACK_TIMEOUT, 0, UR5E_CAN_NODE_ARM, "no feedback while moving");
        } else {
            run_plan(c, fb, &sp);
        }
    }
    /* Hold unless the plan produced this tick's setpoint (the tick that
     * reaches DONE still sends the plan's last point). */
    if (!moving || c->fsm.state == FSM_FAULT || c->fsm.state == FSM_ESTOP) hold_setpoint(c, &sp);
    if (c->fsm.state == FSM_FAULT || c->fsm.state == FSM_ESTOP) {
        c->tracking_pos_m = 0.0;
        c->tracking_rot_rad = 0.0;
    }
    for (int j = 0; j < UR5E_DOF; j++) {
        sp.qd_rad_s[j] = (sp.q_rad[j] - c->sp.q_rad[j]) / c->dt;
        sp.qdd_rad_s2[j] = (sp.qd_rad_s[j] - c->sp.qd_rad_s[j]) / c->dt;
    }

    /* Following error against fresh feedback while the plan moves the arm
     * (not in the hold: the hold decelerates whatever the arm does). */
    const int following = moving && (c->fsm.state == FSM_RUNNING || c->fsm.state == FSM_PAUSED ||
                                      c->fsm.state == FSM_DONE) && fb->valid && fb->fresh;
    const double *q_meas = following ? fb->q_rad : NULL;
    const double *q_cmd_meas = following ? sent_setpoint(c, fb->counter) : NULL;
    const double *q_ref = q_cmd_meas != NULL ? q_cmd_meas : c->sp.q_rad;   /* as the limit layer */
    c->following_rad = 0.0;
    for (int j = 0; following && j < UR5E_DOF; j++) {
        double e = fabs(q_ref[j] - fb->q_rad[j]);
        if (e > c->following_rad) c->following_rad = e;
        if (e > c->following_max_rad) {
            c->following_max_rad = e;
            c->following_max_joint = j;
        }
    }

    /* The limit layer: the one check every setpoint passes just before it leaves. */
    char why[160];
    /* The hold after a fault decelerates at the acceleration limit: jerk is not judged there. */
    exec_limits_t hold_limits = c->limits;
    for (int j = 0; j < UR5E_DOF; j++) hold_limits.qddd_max_rad_s3[j] = INFINITY;
    const int holding = c->fsm.state == FSM_FAULT || c->fsm.state == FSM_ESTOP;
    int lim = exec_limit_layer(holding ? &hold_limits : &c->limits, &c->sp, &sp, q_meas, q_cmd_meas, c->dt, why,
                               (int)sizeof why);
    if (lim != EXEC_LIMIT_OK) {
        if (lim == EXEC_LIMIT_FOLLOWING) {
            const int line = c->seg >= 0 && c->seg < c->plan->num_segments ? c->plan->segments[c->seg].line : 0;
            exec_core_fault(c, EXEC_FAULT_TRACKING_ERROR, 0, UR5E_CAN_NODE_ARM, "segment %d (plan line %d): %s",
                            c->seg, line, why);
        } else {
            exec_core_fault(c, EXEC_FAULT_LIMIT, 0, 0, "limit layer refused a setpoint (segment %d): %s", c->seg, why);
        }
        hold_setpoint(c, &sp);
        for (int j = 0; j < UR5E_DOF; j++) {
            sp.qd_rad_s[j] = (sp.q_rad[j] - c->sp.q_rad[j]) / c->dt;
            sp.qdd_rad_s2[j] = (sp.qd_rad_s[j] - c->sp.qd_rad_s[j]) / c->dt;
        }
        /* The hold itself is not judged by the following bound (it only decelerates). */
        if (exec_limit_layer(&hold_limits, &c->sp, &sp, NULL, NULL, c->dt, why, (int)sizeof why) != EXEC_LIMIT_OK) {
            /* Not even the hold passes (e.g. a non-finite previous state): repeat the last good setpoint. */
            sp = c->sp;
            memset(sp.qd_rad_s, 0, sizeof sp.qd_rad_s);
            memset(sp.qdd_rad_s2, 0, sizeof sp.qdd_rad_s2);
        }
    }
    c->sp = sp;
    *out = sp;
    /* The caller sends it with c->counter: kept for the following check of the feedback that answers it. */
    const unsigned slot = c->counter % EXEC_SENT_HISTORY;
    memcpy(c->sent_q_rad[slot], sp.q_rad, sizeof c->sent_q_rad[slot]);
    c->sent_counter[slot] = c->counter;
    c->sent_valid[slot] = 1;

    /* Hold bookkeeping: rest counts only with the command at rest and a fresh measurement. */
    if (c->fsm.state == FSM_FAULT || c->fsm.state == FSM_ESTOP) {
        c->hold_ticks++;
        int cmd_rest = 1;
        for (int j = 0; j < UR5E_DOF; j++)
            if (sp.qd_rad_s[j] != 0.0) cmd_rest = 0;
        if (!cmd_rest) c->rest_sets = 0;
        else if (fb->valid && fb->fresh) c->rest_sets = c->meas_speed_rad_s < EXEC_REST_QD_RAD_S ? c->rest_sets + 1 : 0;
    }
    return 0;
}

double exec_core_segment_progress(const exec_core_t *c)
{
    if (c->seg < 0) return 0.0;
    if (c->seg >= c->plan->num_segments) return 1.0;
    const wpf_segment_t *s = &c->plan->segments[c->seg];
    if (s->kind == WPF_SEG_JOINT && s->num_waypoints > 0) return c->s < 1.0 ? c->s : 1.0;
    if (s->kind == WPF_SEG_LINE) return c->s;
    return 0.0;
}

double exec_core_plan_progress(const exec_core_t *c)
{
    int n = c->plan->num_segments;
    if (n == 0) return c->fsm.state == FSM_DONE ? 1.0 : 0.0;
    if (c->seg < 0) return 0.0;
    if (c->seg >= n) return 1.0;
    return ((double)c->seg + exec_core_segment_progress(c)) / n;
}
