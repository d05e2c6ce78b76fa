/* The executive's tick (exec_core) on a whole pick-and-place plan against a
 * simulated arm with servo lag and a gripper that stalls on a piece; every
 * value checked here is computed in the test from the setpoints and the
 * simulated measurements (finite differences, distance to the straight line),
 * not taken from the executive's own telemetry. Also: pause/resume on a line,
 * abort and e-stop holds, grip timeout, home mismatch, a singular line refused
 * at load, the limit layer on its own, the flight recorder. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../tap.h"
#include "exec_core.h"
#include "exec_limits.h"
#include "recorder.h"
#include "test_util.h"

static wpf_plan_t g_plan;
static traj_plan_t g_traj;
static exec_core_t g_core;
static recorder_t g_rec;

static const double HOME[UR5E_DOF] = {0, -1.5708, 1.5708, -1.5708, -1.5708, 0};
static const double ABOVE[UR5E_DOF] = {0.3, -1.2, 1.6, -1.97, -1.5708, 0.3};
static const double DOWN[UR5E_DOF] = {0.3, -1.1, 1.75, -2.22, -1.5708, 0.3};
static const double ABOVE2[UR5E_DOF] = {-0.4, -1.3, 1.7, -1.97, -1.5708, -0.4};
static const double DOWN2[UR5E_DOF] = {-0.4, -1.2, 1.85, -2.22, -1.5708, -0.4};

static void build_pick_place(void)
{
    plan_begin(&g_plan, HOME, 0.16);
    g_plan.num_parts = 2;
    g_plan.parts[0].piece = 'L';
    g_plan.parts[0].k = 0;
    g_plan.parts[1].piece = 'L';
    g_plan.parts[1].k = 1;
    double w1[2][UR5E_DOF] = {{0.15, -1.4, 1.6, -1.8, -1.5708, 0.1}, {0}};
    memcpy(w1[1], ABOVE, sizeof ABOVE);
    plan_add_joint(&g_plan, 2, (const double(*)[UR5E_DOF])w1);
    plan_add_grip(&g_plan, 0.08, 0.0);
    plan_add_line(&g_plan, 0.05, DOWN);
    plan_add_grip(&g_plan, 0.02, 0.0);   /* closes onto the 30 mm piece: stalls */
    plan_add_event(&g_plan, WPF_SEG_PICK, 'L', 0);
    plan_add_line(&g_plan, 0.05, ABOVE);
    plan_add_joint(&g_plan, 1, (const double(*)[UR5E_DOF])&ABOVE2);
    plan_add_line(&g_plan, 0.05, DOWN2);
    plan_add_event(&g_plan, WPF_SEG_PLACE, 'L', 1);
    plan_add_grip(&g_plan, 0.08, 0.0);
    plan_add_line(&g_plan, 0.1, ABOVE2);
    plan_add_joint(&g_plan, 1, (const double(*)[UR5E_DOF])&HOME);
}

static void tcp_of(const double q[UR5E_DOF], double p[3])
{
    double F[16], T_ft[16], T[16];
    ur5e_fk(q, F);
    wpf_tcp_transform(&g_plan, T_ft);
    kin_mat_mul(F, T_ft, T);
    p[0] = T[3];
    p[1] = T[7];
    p[2] = T[11];
}

static double dist_to_segment(const double p[3], const double a[3], const double b[3])
{
    double u[3], d[3], L = 0, t = 0;
    for (int i = 0; i < 3; i++) {
        u[i] = b[i] - a[i];
        d[i] = p[i] - a[i];
        L += u[i] * u[i];
        t += d[i] * u[i];
    }
    t = L > 0 ? t / L : 0;
    if (t < 0) t = 0;
    if (t > 1) t = 1;
    double s = 0;
    for (int i = 0; i < 3; i++) s += (d[i] - t * u[i]) * (d[i] - t * u[i]);
    return sqrt(s);
}

typedef struct {
    double max_v, max_a;          /* largest |v|/limit, |a|/limit of the setpoints */
    double max_line_dev_m;        /* largest distance of the measured TCP from its line */
    double max_following_rad;     /* largest |setpoint - measurement it was computed with| while RUNNING */
    long ticks;
    long grip_ticks;              /* ticks spent in grip segments */
    int pauses;
    char why[400];
    int ok;
} run_stats_t;

/* Run the loaded plan to a terminal state; commands injected by a callback. */
typedef exec_cmd_t (*cmd_fn)(long tick, const exec_core_t *c, void *user);

static void run_plan(double rate_hz, double tau_s, double piece_w, cmd_fn fn, void *user, run_stats_t *st,
                     long max_ticks, int gripper_stuck)
{
    memset(st, 0, sizeof *st);
    st->ok = 1;
    double dt = 1.0 / rate_hz;
    wpf_error_t err;
    if (exec_core_init(&g_core, &g_plan, &g_traj, dt, &err) != 0) {
        snprintf(st->why, sizeof st->why, "init: %s", err.msg);
        st->ok = 0;
        return;
    }
    sim_arm_t arm;
    sim_arm_init(&arm, HOME, tau_s);
    arm.piece_w_m = piece_w;
    if (gripper_stuck) arm.grip_speed_m_s = 0.0;
    exec_feedback_t fb;
    sim_arm_feedback(&arm, &fb);
    if (exec_core_ready(&g_core, &fb) != 0 || exec_core_start(&g_core) != 0) {
        snprintf(st->why, sizeof st->why, "start refused: %s", g_core.fault_text);
        st->ok = 0;
        return;
    }
    double q_prev[UR5E_DOF], v_prev[UR5E_DOF] = {0};
    memcpy(q_prev, HOME, sizeof q_prev);
    int line_seg = -1;
    double la[3], lb[3];
    exec_setpoint_t sp;
    long terminal = 0;
    for (long t = 0; t < max_ticks; t++) {
        exec_cmd_t cmd = fn ? fn(t, &g_core, user) : EXEC_CMD_NONE;
        if (cmd == EXEC_CMD_PAUSE) st->pauses++;
        g_core.counter = (uint16_t)t;
        /* following error: the last setpoint that left (q_prev) vs the feedback this tick gets */
        double follow = 0;
        for (int j = 0; j < UR5E_DOF; j++)
            if (fabs(q_prev[j] - fb.q_rad[j]) > follow) follow = fabs(q_prev[j] - fb.q_rad[j]);
        int moving_before = g_core.fsm.state == FSM_RUNNING || g_core.fsm.state == FSM_PAUSED;
        if (exec_core_tick(&g_core, &fb, cmd, &sp) != 0) {
            snprintf(st->why, sizeof st->why, "tick %ld refused", t);
            st->ok = 0;
            return;
        }
        if (moving_before && !(g_core.fsm.state == FSM_FAULT || g_core.fsm.state == FSM_ESTOP) &&
            follow > st->max_following_rad)
            st->max_following_rad = follow;
        for (int j = 0; j < UR5E_DOF; j++) {
            double v = (sp.q_rad[j] - q_prev[j]) / dt, a = (v - v_prev[j]) / dt;
            if (fabs(v) / UR5E_JOINT_VEL_LIMIT_RAD_S > st->max_v) st->max_v = fabs(v) / UR5E_JOINT_VEL_LIMIT_RAD_S;
            if (fabs(a) / UR5E_JOINT_ACC_LIMIT_RAD_S2 > st->max_a) st->max_a = fabs(a) / UR5E_JOINT_ACC_LIMIT_RAD_S2;
            q_prev[j] = sp.q_rad[j];
            v_prev[j] = v;
        }
        sim_arm_step(&arm, &sp, (uint16_t)t, dt, &fb);
        /* Line segments: where did the arm really go? The line runs from the TCP where the segment
         * started (commanded) to its `to`. */
        if (g_core.seg_entered && g_core.seg >= 0 && g_core.seg < g_plan.num_segments &&
            g_plan.segments[g_core.seg].kind == WPF_SEG_LINE &&
            (g_core.fsm.state == FSM_RUNNING || g_core.fsm.state == FSM_PAUSED)) {
            if (line_seg != g_core.seg) {
                line_seg = g_core.seg;
                memcpy(la, (double[3]){g_core.line.T0[3], g_core.line.T0[7], g_core.line.T0[11]}, sizeof la);
                memcpy(lb, g_plan.segments[line_seg].to_p_m, sizeof lb);
            }
            double p[3];
            tcp_of(fb.q_rad, p);
            double dev = dist_to_segment(p, la, lb);
            if (dev > st->max_line_dev_m) st->max_line_dev_m = dev;
        }
        if (g_core.seg >= 0 && g_core.seg < g_plan.num_segments && g_plan.segments[g_core.seg].kind == WPF_SEG_GRIP)
            st->grip_ticks++;
        st->ticks = t + 1;
        if (fsm_is_terminal(g_core.fsm.state) && ++terminal > 200) break;
    }
}

static exec_cmd_t no_cmd(long t, const exec_core_t *c, void *u)
{
    (void)t, (void)c, (void)u;
    return EXEC_CMD_NONE;
}

/* Pause in the middle of every line segment, resume 0.2 s later. */
typedef struct { int last_seg; long resume_at; } pause_ctx_t;
static exec_cmd_t pause_on_lines(long t, const exec_core_t *c, void *u)
{
    pause_ctx_t *pc = u;
    if (c->fsm.state == FSM_PAUSED && t >= pc->resume_at) return EXEC_CMD_RESUME;
    if (c->fsm.state == FSM_RUNNING && c->seg >= 0 && c->seg < c->plan->num_segments &&
        c->plan->segments[c->seg].kind == WPF_SEG_LINE && c->seg != pc->last_seg && c->s > 0.4) {
        pc->last_seg = c->seg;
        pc->resume_at = t + 100;
        return EXEC_CMD_PAUSE;
    }
    return EXEC_CMD_NONE;
}

typedef struct { int seg_kind; double s_at; exec_cmd_t cmd; int sent; } inject_ctx_t;
static exec_cmd_t inject(long t, const exec_core_t *c, void *u)
{
    (void)t;
    inject_ctx_t *ic = u;
    if (!ic->sent && c->seg >= 0 && c->seg < c->plan->num_segments &&
        (int)c->plan->segments[c->seg].kind == ic->seg_kind && c->s > ic->s_at) {
        ic->sent = 1;
        return ic->cmd;
    }
    return EXEC_CMD_NONE;
}

static void test_full_plan(double rate_hz, double tau_s)
{
    char name[160];
    snprintf(name, sizeof name,
             "core: pick-and-place plan at %.0f Hz, servo lag %.0f ms: DONE at home, limits every tick, line deviation < 1 mm",
             rate_hz, tau_s * 1e3);
    tap_begin(name);
    build_pick_place();
    run_stats_t st;
    run_plan(rate_hz, tau_s, 0.03, no_cmd, NULL, &st, (long)(120 * rate_hz), 0);
    CHECK(st.ok, "%s", st.why);
    CHECK(g_core.fsm.state == FSM_DONE && g_core.fault_code == EXEC_FAULT_NONE, "ended %s: %s",
          fsm_state_name(g_core.fsm.state), g_core.fault_text);
    CHECK(memcmp(g_core.sp.q_rad, HOME, sizeof HOME) == 0, "does not end exactly at home");
    CHECK(st.max_v <= 1.0 && st.max_a <= 1.0, "setpoints at %.4f / %.4f of the velocity / acceleration limits", st.max_v,
          st.max_a);
    CHECK(st.max_line_dev_m < 1e-3, "measured TCP left its line by %.6f m", st.max_line_dev_m);
    CHECK(g_core.tracking_pos_max_m < 1e-3, "recorded tracking error %.6f m", g_core.tracking_pos_max_m);
    /* The grips waited for the fingers: 0.08 -> 0.03 (stall) at 0.1 m/s is 0.5 s, and the open 0.03 -> 0.08. */
    CHECK(st.grip_ticks >= (long)(0.9 * rate_hz), "grips took only %ld ticks", st.grip_ticks);
    /* The normal runs stay clear of the following bound (and the executive's telemetry agrees with the test). */
    CHECK(st.max_following_rad < EXEC_FOLLOWING_BOUND_RAD, "following error %.6f rad reaches the bound %g",
          st.max_following_rad, EXEC_FOLLOWING_BOUND_RAD);
    CHECK(fabs(g_core.following_max_rad - st.max_following_rad) < 1e-12, "telemetry following max %.9f, test %.9f",
          g_core.following_max_rad, st.max_following_rad);
    printf("# %.0f Hz lag %.0f ms: %ld ticks (%.2f s), line deviation max %.3g m, tracking max %.3g m / %.3g rad, "
           "v/a max %.3f/%.3f of the limits, joint following max %.4f rad (bound %g)\n",
           rate_hz, tau_s * 1e3, st.ticks, st.ticks / rate_hz, st.max_line_dev_m, g_core.tracking_pos_max_m,
           g_core.tracking_rot_max_rad, st.max_v, st.max_a, st.max_following_rad, EXEC_FOLLOWING_BOUND_RAD);
    tap_end();
}

static void test_pause_on_lines(void)
{
    tap_begin("core: pause and resume in the middle of every line: stops on the line, limits hold, DONE");
    build_pick_place();
    run_stats_t st;
    pause_ctx_t pc = {-1, 0};
    run_plan(500, 0.005, 0.03, pause_on_lines, &pc, &st, 60000, 0);
    CHECK(st.ok, "%s", st.why);
    CHECK(st.pauses == 4, "%d pauses (4 lines)", st.pauses);
    CHECK(g_core.fsm.state == FSM_DONE, "ended %s: %s", fsm_state_name(g_core.fsm.state), g_core.fault_text);
    CHECK(st.max_v <= 1.0 && st.max_a <= 1.0, "limits %.4f %.4f", st.max_v, st.max_a);
    CHECK(st.max_line_dev_m < 1e-3, "line deviation %.6f m", st.max_line_dev_m);
    tap_end();
}

static void test_hold(exec_cmd_t cmd, wpf_seg_kind_t kind, fsm_state_t want_state, int want_fault)
{
    char name[128];
    snprintf(name, sizeof name, "core: %s during a %s segment: %s, decelerates within limits to rest",
             cmd == EXEC_CMD_ABORT ? "abort" : "e-stop", wpf_seg_kind_name(kind), fsm_state_name(want_state));
    tap_begin(name);
    build_pick_place();
    run_stats_t st;
    inject_ctx_t ic = {(int)kind, 0.5, cmd, 0};
    run_plan(500, 0.005, 0.03, inject, &ic, &st, 60000, 0);
    CHECK(st.ok, "%s", st.why);
    CHECK(ic.sent, "command never injected");
    CHECK(g_core.fsm.state == want_state && g_core.fault_code == want_fault, "state %s fault %d (%s)",
          fsm_state_name(g_core.fsm.state), g_core.fault_code, g_core.fault_text);
    CHECK(st.max_v <= 1.0 && st.max_a <= 1.0, "limits %.4f %.4f", st.max_v, st.max_a);
    double vmax = 0;
    for (int j = 0; j < UR5E_DOF; j++)
        if (fabs(g_core.sp.qd_rad_s[j]) > vmax) vmax = fabs(g_core.sp.qd_rad_s[j]);
    CHECK(vmax == 0.0, "still moving at the end (%.6f rad/s)", vmax);
    CHECK(g_core.sp.grip_width_m <= 0.03 || kind != WPF_SEG_LINE || g_core.held_piece == 0,
          "grip released while holding a piece");
    tap_end();
}

static void test_grip_timeout_and_home(void)
{
    tap_begin("core: a gripper that never gets there is a FAULT_GRIP; a wrong start pose is refused");
    build_pick_place();
    run_stats_t st;
    run_plan(500, 0.0, 0.0, no_cmd, NULL, &st, 60000, 1);
    CHECK(g_core.fsm.state == FSM_FAULT && g_core.fault_code == EXEC_FAULT_GRIP, "state %s fault %d (%s)",
          fsm_state_name(g_core.fsm.state), g_core.fault_code, g_core.fault_text);
    CHECK(strstr(g_core.fault_text, "not reached nor stalled") != NULL, "message: %s", g_core.fault_text);

    wpf_error_t err;
    CHECK(exec_core_init(&g_core, &g_plan, &g_traj, 0.002, &err) == 0, "init");
    exec_feedback_t fb;
    sim_arm_t arm;
    double off[UR5E_DOF];
    memcpy(off, HOME, sizeof off);
    off[1] += 0.05;
    sim_arm_init(&arm, off, 0);
    sim_arm_feedback(&arm, &fb);
    CHECK(exec_core_ready(&g_core, &fb) != 0 && g_core.fsm.state == FSM_FAULT, "start 0.05 rad from home accepted");
    CHECK(strstr(g_core.fault_text, "not at the plan's home: joint 2") != NULL, "message: %s", g_core.fault_text);
    exec_setpoint_t sp;
    CHECK(exec_core_tick(&g_core, &fb, EXEC_CMD_NONE, &sp) == 0 && memcmp(sp.q_rad, off, sizeof off) == 0,
          "after the refusal it must hold the measured position");
    tap_end();
}

/* Issue 14: the pads turn a held piece (grip with a rotation after the pick) while the fingers stay
 * STALLED on it; the transit after that grip must wait until the pads reached their rotation. */
static void test_stall_waits_for_rotation(void)
{
    tap_begin("core: a grip that turns a held piece ends when the pads reach the rotation, not at the stall");
    const double rot_rad = 1.5707963267948966, pad_speed_rad_s = 3.0;
    plan_begin(&g_plan, HOME, 0.16);
    g_plan.num_parts = 1;
    g_plan.parts[0].piece = 'L';
    plan_add_joint(&g_plan, 1, (const double(*)[UR5E_DOF])&ABOVE);
    plan_add_line(&g_plan, 0.05, DOWN);
    plan_add_grip(&g_plan, 0.02, 0.0);   /* stalls on the 30 mm piece */
    plan_add_event(&g_plan, WPF_SEG_PICK, 'L', 0);
    plan_add_line(&g_plan, 0.05, ABOVE);
    const int turn_seg = g_plan.num_segments;
    plan_add_grip(&g_plan, 0.02, rot_rad);   /* still stalled: only the pads move */
    plan_add_joint(&g_plan, 1, (const double(*)[UR5E_DOF])&ABOVE2);
    wpf_error_t err;
    CHECK(exec_core_init(&g_core, &g_plan, &g_traj, 0.002, &err) == 0, "init: %s", err.msg);
    sim_arm_t arm;
    sim_arm_init(&arm, HOME, 0.0);
    arm.piece_w_m = 0.03;
    arm.rot_speed_rad_s = pad_speed_rad_s;
    exec_feedback_t fb;
    sim_arm_feedback(&arm, &fb);
    CHECK(exec_core_ready(&g_core, &fb) == 0 && exec_core_start(&g_core) == 0, "start: %s", g_core.fault_text);
    exec_setpoint_t sp;
    long turn_ticks = 0;
    double rot_at_transit = -1;
    for (long t = 0; t < 20000 && !fsm_is_terminal(g_core.fsm.state); t++) {
        g_core.counter = (uint16_t)t;
        CHECK(exec_core_tick(&g_core, &fb, EXEC_CMD_NONE, &sp) == 0, "tick %ld", t);
        if (g_core.seg == turn_seg) turn_ticks++;
        if (g_core.seg == turn_seg + 1 && rot_at_transit < 0) rot_at_transit = arm.rot_rad;
        sim_arm_step(&arm, &sp, (uint16_t)t, 0.002, &fb);
    }
    CHECK(g_core.fsm.state == FSM_DONE, "state %s (%s)", fsm_state_name(g_core.fsm.state), g_core.fault_text);
    CHECK(fabs(rot_at_transit - rot_rad) <= UR5E_CAN_GRIP_ROT_AT_SETPOINT_RAD,
          "the transit began with the pads at %.4f rad of %.4f", rot_at_transit, rot_rad);
    /* The turn takes rot / speed (0.52 s = 262 ticks); the stall alone would have ended it at once. */
    CHECK((double)turn_ticks * 0.002 >= 0.95 * rot_rad / pad_speed_rad_s, "the turning grip lasted %ld ticks",
          turn_ticks);
    tap_end();
}

static void test_singular_line_refused(void)
{
    tap_begin("core: a line through the wrist singularity is refused at load, naming the plan line");
    plan_begin(&g_plan, HOME, 0.16);
    double a[UR5E_DOF] = {0.3, -1.2, 1.6, -1.97, 0.3, 0.3};
    double b[UR5E_DOF] = {0.3, -1.2, 1.6, -1.97, -0.3, 0.3};   /* q5 crosses 0 on the way */
    plan_add_joint(&g_plan, 1, (const double(*)[UR5E_DOF])&a);
    plan_add_line(&g_plan, 0.05, b);
    g_plan.segments[1].line = 42;
    wpf_error_t err;
    int rc = exec_core_init(&g_core, &g_plan, &g_traj, 0.002, &err);
    CHECK(rc != 0 && err.line == 42 && strstr(err.msg, "singular") != NULL, "rc %d line %d: %s", rc, err.line, err.msg);
    /* The same line kept away from q5 = 0 is accepted. */
    b[4] = 0.1;
    a[4] = 0.6;
    plan_begin(&g_plan, HOME, 0.16);
    plan_add_joint(&g_plan, 1, (const double(*)[UR5E_DOF])&a);
    plan_add_line(&g_plan, 0.05, b);
    rc = exec_core_init(&g_core, &g_plan, &g_traj, 0.002, &err);
    CHECK(rc == 0, "regular line refused: %s", err.msg);
    tap_end();
}

static void test_limit_layer(void)
{
    tap_begin("limit layer: refuses NaN, position, velocity and acceleration violations; passes legal setpoints");
    build_pick_place();
    wpf_error_t err;
    CHECK(exec_core_init(&g_core, &g_plan, &g_traj, 0.002, &err) == 0, "init");
    const exec_limits_t *L = &g_core.limits;
    const double dt = 0.002;
    exec_setpoint_t prev, sp;
    memset(&prev, 0, sizeof prev);
    memcpy(prev.q_rad, HOME, sizeof HOME);
    prev.grip_width_m = 0.05;
    prev.grip_force_n = 20;
    char why[160];
    /* velocity 3.0 rad/s reached from 2.99 (accel 5 rad/s^2): legal */
    sp = prev;
    prev.qd_rad_s[0] = 2.99;
    prev.qdd_rad_s2[0] = 5.0;   /* ... from 5 rad/s^2: no jerk */
    sp.q_rad[0] += 3.0 * dt;
    sp.qd_rad_s[0] = 3.0;
    CHECK(exec_limit_layer(L, &prev, &sp, NULL, NULL, dt, why, sizeof why) == 0, "legal refused: %s", why);
    /* the same from 4 rad/s^2: jerk 500 rad/s^3 over the limit; from 4.5: 250, legal */
    prev.qdd_rad_s2[0] = 4.0;
    CHECK(exec_limit_layer(L, &prev, &sp, NULL, NULL, dt, why, sizeof why) == EXEC_LIMIT_REFUSED && strstr(why, "jerk"),
          "jerk 500 rad/s^3 passed (%s)", why);
    prev.qdd_rad_s2[0] = 4.5;
    CHECK(exec_limit_layer(L, &prev, &sp, NULL, NULL, dt, why, sizeof why) == 0, "jerk 250 rad/s^3 refused: %s", why);
    prev.qdd_rad_s2[0] = 0.0;
    /* velocity over pi */
    sp = prev;
    prev.qd_rad_s[0] = 3.14;
    sp.q_rad[0] += 3.15 * dt;
    CHECK(exec_limit_layer(L, &prev, &sp, NULL, NULL, dt, why, sizeof why) != 0 && strstr(why, "velocity"), "velocity: %s", why);
    /* acceleration: a jump from rest to 0.1 rad/s in one tick is 50 rad/s^2 */
    prev.qd_rad_s[0] = 0.0;
    sp = prev;
    sp.q_rad[0] += 0.1 * dt;
    CHECK(exec_limit_layer(L, &prev, &sp, NULL, NULL, dt, why, sizeof why) != 0 && strstr(why, "acceleration"), "accel: %s", why);
    /* position */
    sp = prev;
    sp.q_rad[2] = M_PI + 1e-9;
    prev.q_rad[2] = sp.q_rad[2];
    CHECK(exec_limit_layer(L, &prev, &sp, NULL, NULL, dt, why, sizeof why) != 0 && strstr(why, "joint 3"), "position: %s", why);
    memcpy(prev.q_rad, HOME, sizeof HOME);
    /* NaN */
    sp = prev;
    sp.q_rad[4] = NAN;
    CHECK(exec_limit_layer(L, &prev, &sp, NULL, NULL, dt, why, sizeof why) != 0 && strstr(why, "not finite"), "nan: %s", why);
    /* gripper */
    sp = prev;
    sp.grip_width_m = 0.2;
    CHECK(exec_limit_layer(L, &prev, &sp, NULL, NULL, dt, why, sizeof why) != 0 && strstr(why, "gripper"), "gripper: %s", why);
    tap_end();

    tap_begin("limit layer: joint following bound (last setpoint vs measured, per joint, both signs), checked last");
    const double b = EXEC_FOLLOWING_BOUND_RAD;
    sp = prev;   /* legal: at rest at HOME */
    double meas[UR5E_DOF];
    /* Judged against the last setpoint that left (prev), not the new one: with
     * joint 2 moving at 2 rad/s, the new setpoint is 4 mrad further. */
    prev.qd_rad_s[1] = 2.0;
    sp.q_rad[1] = prev.q_rad[1] + 2.0 * dt;
    sp.qd_rad_s[1] = 2.0;
    memcpy(meas, prev.q_rad, sizeof meas);
    meas[1] = prev.q_rad[1] - 0.999 * b;   /* 1.13 b behind the new setpoint */
    CHECK(exec_limit_layer(L, &prev, &sp, meas, NULL, dt, why, sizeof why) == EXEC_LIMIT_OK, "judged by the new setpoint: %s",
          why);
    meas[1] = prev.q_rad[1] - 1.001 * b;
    CHECK(exec_limit_layer(L, &prev, &sp, meas, NULL, dt, why, sizeof why) == EXEC_LIMIT_FOLLOWING &&
              strstr(why, "joint 2 following error") != NULL,
          "moving joint 2 behind by 1.001 bound: %s", why);
    prev.qd_rad_s[1] = 0.0;
    sp = prev;
    memcpy(meas, sp.q_rad, sizeof meas);
    CHECK(exec_limit_layer(L, &prev, &sp, meas, NULL, dt, why, sizeof why) == EXEC_LIMIT_OK, "measured = commanded: %s", why);
    meas[2] = sp.q_rad[2] + 0.999 * b;
    meas[5] = sp.q_rad[5] - 0.999 * b;
    CHECK(exec_limit_layer(L, &prev, &sp, meas, NULL, dt, why, sizeof why) == EXEC_LIMIT_OK, "within the bound: %s", why);
    meas[2] = sp.q_rad[2] + 1.001 * b;
    CHECK(exec_limit_layer(L, &prev, &sp, meas, NULL, dt, why, sizeof why) == EXEC_LIMIT_FOLLOWING &&
              strstr(why, "joint 3 following error") != NULL,
          "measured above by 1.001 bound: %s", why);
    meas[2] = sp.q_rad[2];
    meas[5] = sp.q_rad[5] - 1.001 * b;
    CHECK(exec_limit_layer(L, &prev, &sp, meas, NULL, dt, why, sizeof why) == EXEC_LIMIT_FOLLOWING &&
              strstr(why, "joint 6 following error") != NULL,
          "measured below by 1.001 bound: %s", why);
    CHECK(exec_limit_layer(L, &prev, &sp, NULL, NULL, dt, why, sizeof why) == EXEC_LIMIT_OK, "NULL measurement is checked");
    memcpy(meas, sp.q_rad, sizeof meas);
    meas[0] = NAN;
    CHECK(exec_limit_layer(L, &prev, &sp, meas, NULL, dt, why, sizeof why) == EXEC_LIMIT_FOLLOWING, "NaN measurement passes");
    /* Late feedback: measured on the setpoint it answers (q_cmd_meas), not on the last that left. */
    double q_then[UR5E_DOF];
    memcpy(q_then, sp.q_rad, sizeof q_then);
    memcpy(meas, sp.q_rad, sizeof meas);
    prev.q_rad[1] = q_then[1] + 2.0 * b;   /* 2 bounds of motion since the measured tick */
    sp = prev;
    CHECK(exec_limit_layer(L, &prev, &sp, meas, q_then, dt, why, sizeof why) == EXEC_LIMIT_OK,
          "late feedback judged by the setpoint it answers: %s", why);
    CHECK(exec_limit_layer(L, &prev, &sp, meas, NULL, dt, why, sizeof why) == EXEC_LIMIT_FOLLOWING,
          "without it, by the last setpoint that left");
    meas[1] = q_then[1] - 1.001 * b;
    CHECK(exec_limit_layer(L, &prev, &sp, meas, q_then, dt, why, sizeof why) == EXEC_LIMIT_FOLLOWING &&
              strstr(why, "joint 2 following error") != NULL,
          "late feedback 1.001 bound off the setpoint it answers: %s", why);
    memcpy(prev.q_rad, q_then, sizeof q_then);
    sp = prev;
    memcpy(meas, sp.q_rad, sizeof meas);
    /* A setpoint that breaks a limit is refused as such, whatever the measurement. */
    meas[0] = sp.q_rad[0] + 2 * b;
    sp.q_rad[0] += 0.1 * dt;   /* 50 rad/s^2 from rest */
    CHECK(exec_limit_layer(L, &prev, &sp, meas, NULL, dt, why, sizeof why) == EXEC_LIMIT_REFUSED && strstr(why, "acceleration"),
          "limit before following: %s", why);
    tap_end();
}

/* ---- a blocked joint segment: the following bound ----------------------------- */

#define MAX_REC_TICKS 20000
static double g_sp_free[MAX_REC_TICKS][UR5E_DOF];   /* setpoints of the unblocked run */

/* One tick of the blocked arm model: the lagging arm, with joint bj unable to pass block_at (upwards). */
static void blocked_step(sim_arm_t *arm, const exec_setpoint_t *sp, long t, double dt, int bj, double block_at,
                         exec_feedback_t *fb)
{
    sim_arm_step(arm, sp, (uint16_t)t, dt, fb);
    if (arm->q[bj] > block_at) arm->q[bj] = block_at;
    fb->q_rad[bj] = arm->q[bj];
}

static void test_blocked_joint_segment(void)
{
    tap_begin("core: an arm blocked on a joint segment faults TRACKING_ERROR on the first tick past the following "
              "bound, then only brakes, within limits, to rest");
    build_pick_place();
    const double rate = 500, dt = 1.0 / rate, tau = 0.005;
    const int bj = 0;               /* joint 1 goes 0 -> 0.15 -> 0.3 rad in the first segment */
    const double block_at = 0.1;    /* [rad] */
    wpf_error_t err;
    exec_setpoint_t sp;
    exec_feedback_t fb;
    sim_arm_t arm;
    /* 1. Unblocked: the setpoints of the joint segment (open loop: they do not depend on the measurements). */
    long n_free = 0;
    CHECK(exec_core_init(&g_core, &g_plan, &g_traj, dt, &err) == 0, "init");
    sim_arm_init(&arm, HOME, tau);
    sim_arm_feedback(&arm, &fb);
    CHECK(exec_core_ready(&g_core, &fb) == 0 && exec_core_start(&g_core) == 0, "start");
    for (long t = 0; t < MAX_REC_TICKS && g_core.seg <= 0; t++) {
        g_core.counter = (uint16_t)t;
        exec_core_tick(&g_core, &fb, EXEC_CMD_NONE, &sp);
        memcpy(g_sp_free[t], sp.q_rad, sizeof sp.q_rad);
        n_free = t + 1;
        sim_arm_step(&arm, &sp, (uint16_t)t, dt, &fb);
    }
    CHECK(g_core.fsm.state == FSM_RUNNING && g_core.fault_code == EXEC_FAULT_NONE, "unblocked run: %s",
          g_core.fault_text);

    /* 2. Blocked at block_at: where the test expects the fault, from its own arithmetic. */
    CHECK(exec_core_init(&g_core, &g_plan, &g_traj, dt, &err) == 0, "init");
    sim_arm_init(&arm, HOME, tau);
    sim_arm_feedback(&arm, &fb);
    CHECK(exec_core_ready(&g_core, &fb) == 0 && exec_core_start(&g_core) == 0, "start");
    long expect_fault = -1, fault_tick = -1, same = 0, rest_tick = -1;
    double q_prev[UR5E_DOF], v_prev[UR5E_DOF] = {0}, max_v = 0, max_a = 0, max_after_fault_q = -1e9;
    double q_at_fault = 0, v_at_fault[UR5E_DOF] = {0};   /* last setpoint before the fault and its velocity */
    int speeding_up = 0;                                 /* ticks after the fault where a joint's speed grew */
    memcpy(q_prev, HOME, sizeof q_prev);
    for (long t = 0; t < n_free + 2000; t++) {
        if (expect_fault < 0 && t < n_free) {
            /* the last setpoint that left (before the first tick: the measured start, HOME) vs this feedback */
            const double *last = t > 0 ? g_sp_free[t - 1] : HOME;
            double e = 0;
            for (int j = 0; j < UR5E_DOF; j++)
                if (fabs(last[j] - fb.q_rad[j]) > e) e = fabs(last[j] - fb.q_rad[j]);
            if (e > EXEC_FOLLOWING_BOUND_RAD) expect_fault = t;
        }
        g_core.counter = (uint16_t)t;
        exec_core_tick(&g_core, &fb, EXEC_CMD_NONE, &sp);
        if (fault_tick < 0 && g_core.fsm.state == FSM_FAULT) {
            fault_tick = t;
            q_at_fault = q_prev[bj];
            memcpy(v_at_fault, v_prev, sizeof v_at_fault);
        }
        if (fault_tick < 0 && t < n_free && memcmp(sp.q_rad, g_sp_free[t], sizeof sp.q_rad) == 0) same++;
        if (fault_tick >= 0 && sp.q_rad[bj] > max_after_fault_q) max_after_fault_q = sp.q_rad[bj];
        for (int j = 0; j < UR5E_DOF; j++) {
            double v = (sp.q_rad[j] - q_prev[j]) / dt, a = (v - v_prev[j]) / dt;
            if (fabs(v) / UR5E_JOINT_VEL_LIMIT_RAD_S > max_v) max_v = fabs(v) / UR5E_JOINT_VEL_LIMIT_RAD_S;
            if (fabs(a) / UR5E_JOINT_ACC_LIMIT_RAD_S2 > max_a) max_a = fabs(a) / UR5E_JOINT_ACC_LIMIT_RAD_S2;
            if (fault_tick >= 0 && fabs(v) > fabs(v_prev[j]) + 1e-9) speeding_up++;
            q_prev[j] = sp.q_rad[j];
            v_prev[j] = v;
        }
        blocked_step(&arm, &sp, t, dt, bj, block_at, &fb);
        if (rest_tick < 0 && exec_core_hold_state(&g_core) == EXEC_HOLD_AT_REST) {
            rest_tick = t;
            break;
        }
    }
    CHECK(expect_fault > 0, "the test's own arithmetic finds no tick over the bound (block too late?)");
    CHECK(g_core.fsm.state == FSM_FAULT && g_core.fault_code == EXEC_FAULT_TRACKING_ERROR, "state %s fault %d: %s",
          fsm_state_name(g_core.fsm.state), g_core.fault_code, g_core.fault_text);
    CHECK(strstr(g_core.fault_text, "joint 1 following error") != NULL && strstr(g_core.fault_text, "segment 0") != NULL,
          "message: %s", g_core.fault_text);
    CHECK(fault_tick == expect_fault, "fault at tick %ld, expected %ld", fault_tick, expect_fault);
    CHECK(same == fault_tick, "%ld of the %ld setpoints before the fault equal the unblocked run's", same, fault_tick);
    CHECK(max_v <= 1.0 && max_a <= 1.0, "limits %.4f %.4f", max_v, max_a);
    /* The hold only brakes: no joint speeds up, and joint 1 goes no further than its braking distance when the
     * fastest joint stops at the planned deceleration (all joints scaled together): |v1| T / 2 with
     * T = max |v| / a, plus a tick of discretization. */
    double vfast = 0;
    for (int j = 0; j < UR5E_DOF; j++)
        if (fabs(v_at_fault[j]) > vfast) vfast = fabs(v_at_fault[j]);
    const double brake = fabs(v_at_fault[bj]) * (vfast / (EXEC_PLAN_LIMIT_FRACTION * UR5E_JOINT_ACC_LIMIT_RAD_S2)) / 2 +
                         fabs(v_at_fault[bj]) * dt;
    CHECK(speeding_up == 0, "%d joint-ticks sped up after the fault", speeding_up);
    CHECK(max_after_fault_q <= q_at_fault + brake + 1e-12, "hold went to %.4f rad, from %.4f at %.3f rad/s (braking %.4f)",
          max_after_fault_q, q_at_fault, v_at_fault[bj], brake);
    CHECK(rest_tick > fault_tick, "hold never at rest against the block");
    printf("# blocked joint 1 at %.3f rad: fault at tick %ld (%.3f s, commanded %.4f rad at %.3f rad/s), hold to %.4f "
           "rad, at rest %ld ticks later\n",
           block_at, fault_tick, fault_tick * dt, q_at_fault, v_at_fault[bj], max_after_fault_q, rest_tick - fault_tick);
    tap_end();
}

/* ---- late feedback: the following bound against the setpoint it answers -------- */

#define FB_DELAY_MAX 64
typedef struct {
    exec_feedback_t fb[FB_DELAY_MAX];   /* the arm's feedback by tick % FB_DELAY_MAX */
} fb_delay_t;

/* A fast joint move: joint 1 2.4 rad, joint 2 0.6 rad, and back (plan speed: the traj limits). */
static void build_fast_joint_move(void)
{
    plan_begin(&g_plan, HOME, 0.16);
    double w[2][UR5E_DOF];
    memcpy(w[0], HOME, sizeof HOME);
    w[0][0] += 2.4;
    w[0][1] += 0.6;
    memcpy(w[1], HOME, sizeof HOME);
    plan_add_joint(&g_plan, 2, (const double(*)[UR5E_DOF])w);
}

/* Runs the fast move at rate with servo lag tau and every feedback delay ticks late (fresh when it arrives);
 * joint bj blocked at block_at (upwards) unless bj < 0. Returns ticks run; *old_max / *new_max: the test's own
 * following error by the last setpoint sent / by the setpoint the feedback answers (while running), and
 * *expect_fault the first tick where the second passes the bound (-1: none). */
static long run_delayed(double rate, double tau, int delay, int bj, double block_at, double *old_max, double *new_max,
                        long *expect_fault, long *fault_tick)
{
    static fb_delay_t line;
    static double sent[MAX_REC_TICKS][UR5E_DOF];
    const double dt = 1.0 / rate;
    wpf_error_t err;
    exec_setpoint_t sp;
    exec_feedback_t fb, arm_fb;
    sim_arm_t arm;
    *old_max = *new_max = 0;
    *expect_fault = *fault_tick = -1;
    if (exec_core_init(&g_core, &g_plan, &g_traj, dt, &err) != 0) return -1;
    sim_arm_init(&arm, HOME, tau);
    sim_arm_feedback(&arm, &fb);
    if (exec_core_ready(&g_core, &fb) != 0 || exec_core_start(&g_core) != 0) return -1;
    fb.fresh = 0;
    long t;
    for (t = 0; t < MAX_REC_TICKS; t++) {
        if (t >= delay + 1) {
            fb = line.fb[(t - 1 - delay) % FB_DELAY_MAX];   /* answers SYNC t - 1 - delay */
        } else {
            fb.fresh = 0;   /* nothing new yet */
        }
        int running = g_core.fsm.state == FSM_RUNNING;
        if (running && fb.fresh && t >= 1) {
            double eo = 0, en = 0;
            for (int j = 0; j < UR5E_DOF; j++) {
                double o = fabs(sent[t - 1][j] - fb.q_rad[j]), n = fabs(sent[fb.counter][j] - fb.q_rad[j]);
                if (o > eo) eo = o;
                if (n > en) en = n;
            }
            if (eo > *old_max) *old_max = eo;
            if (en > *new_max) *new_max = en;
            if (*expect_fault < 0 && en > EXEC_FOLLOWING_BOUND_RAD) *expect_fault = t;
        }
        g_core.counter = (uint16_t)t;
        exec_core_tick(&g_core, &fb, EXEC_CMD_NONE, &sp);
        if (*fault_tick < 0 && g_core.fsm.state == FSM_FAULT) *fault_tick = t;
        memcpy(sent[t], sp.q_rad, sizeof sp.q_rad);
        sim_arm_step(&arm, &sp, (uint16_t)t, dt, &arm_fb);
        if (bj >= 0 && arm.q[bj] > block_at) {
            arm.q[bj] = block_at;
            arm_fb.q_rad[bj] = block_at;
        }
        line.fb[t % FB_DELAY_MAX] = arm_fb;
        if (fsm_is_terminal(g_core.fsm.state)) break;
    }
    return t;
}

static void test_late_feedback(void)
{
    tap_begin("core: feedback 20 ticks late at 1 kHz is judged against the setpoint it answers: a fast joint move that "
              "the last-sent rule would fault runs to DONE; a blocked joint still faults on the first late tick over "
              "the bound");
    build_fast_joint_move();
    const double rate = 1000, tau = 0.005;
    const int delay = 20;
    double old_max, new_max;
    long expect, fault;
    long ticks = run_delayed(rate, tau, delay, -1, 0, &old_max, &new_max, &expect, &fault);
    CHECK(ticks > 0, "set-up failed");
    CHECK(old_max > EXEC_FOLLOWING_BOUND_RAD, "the case does not need the rule: last-sent error only %.4f rad",
          old_max);
    CHECK(g_core.fsm.state == FSM_DONE && g_core.fault_code == EXEC_FAULT_NONE, "ended %s: %s",
          fsm_state_name(g_core.fsm.state), g_core.fault_text);
    CHECK(new_max < EXEC_FOLLOWING_BOUND_RAD && fabs(g_core.following_max_rad - new_max) < 1e-12,
          "following max %.6f (telemetry %.6f) rad", new_max, g_core.following_max_rad);
    printf("# %d ticks late at %.0f Hz, lag %.0f ms: following error by the last setpoint sent %.4f rad, by the "
           "setpoint answered %.4f rad (bound %g); %ld ticks\n",
           delay, rate, tau * 1e3, old_max, new_max, EXEC_FOLLOWING_BOUND_RAD, ticks);
    /* Blocked: joint 1 cannot pass 1.0 rad on its way to 2.4. */
    run_delayed(rate, tau, delay, 0, HOME[0] + 1.0, &old_max, &new_max, &expect, &fault);
    CHECK(expect > 0, "the test's own arithmetic finds no late tick over the bound");
    CHECK(g_core.fault_code == EXEC_FAULT_TRACKING_ERROR && strstr(g_core.fault_text, "joint 1 following error"),
          "fault %d: %s", g_core.fault_code, g_core.fault_text);
    CHECK(fault == expect, "fault at tick %ld, expected %ld", fault, expect);
    printf("# blocked at %.2f rad with feedback %d ticks late: fault at tick %ld\n", HOME[0] + 1.0, delay, fault);
    tap_end();
}

/* ---- hold to rest -------------------------------------------------------------- */

typedef struct {
    double tau_s;          /* arm lag [s] */
    double drift_rad_s;    /* after the e-stop: joint 6 measured creeping at this speed */
    double frame_qd_rad_s; /* after the e-stop: joint 2 velocity frame reports this (positions at rest) */
    int stale;             /* after the e-stop: no fresh feedback at all */
} hold_case_t;

typedef struct {
    long estop_tick, ramp_end_tick, rest_tick, timeout_tick; /* ticks (-1: never) */
    int rest_while_moving;     /* AT_REST reported while the test saw the arm move [count] */
    int rest_early;            /* AT_REST before EXEC_REST_CONFIRM_SETS quiet ticks [count] */
    double max_v, max_a;       /* of the limits */
    double grip_w;             /* commanded width at the end [m] */
    char held;
} hold_result_t;

static void run_hold_case(const hold_case_t *hc, hold_result_t *r)
{
    memset(r, 0, sizeof *r);
    r->estop_tick = r->ramp_end_tick = r->rest_tick = r->timeout_tick = -1;
    build_pick_place();
    const double rate = 500, dt = 1.0 / rate;
    wpf_error_t err;
    exec_setpoint_t sp;
    exec_feedback_t fb;
    sim_arm_t arm;
    if (exec_core_init(&g_core, &g_plan, &g_traj, dt, &err) != 0) return;
    sim_arm_init(&arm, HOME, hc->tau_s);
    arm.piece_w_m = 0.03;
    sim_arm_feedback(&arm, &fb);
    if (exec_core_ready(&g_core, &fb) != 0 || exec_core_start(&g_core) != 0) return;
    double q_prev[UR5E_DOF], v_prev[UR5E_DOF] = {0}, meas_prev[UR5E_DOF];
    memcpy(q_prev, HOME, sizeof q_prev);
    memcpy(meas_prev, HOME, sizeof meas_prev);
    long quiet = 0;   /* consecutive ticks the test saw the arm (and the command) at rest */
    double drift = 0; /* measurement creep accumulated after the e-stop [rad] */
    for (long t = 0; t < 60000; t++) {
        exec_cmd_t cmd = EXEC_CMD_NONE;
        /* e-stop in the middle of the lift line after the pick (the piece is held) */
        if (r->estop_tick < 0 && g_core.held_piece && g_core.seg >= 0 &&
            g_plan.segments[g_core.seg].kind == WPF_SEG_LINE && g_core.s > 0.5) {
            cmd = EXEC_CMD_ESTOP;
            r->estop_tick = t;
        }
        g_core.counter = (uint16_t)t;
        exec_core_tick(&g_core, &fb, cmd, &sp);
        int cmd_moving = 0;
        for (int j = 0; j < UR5E_DOF; j++) {
            double v = (sp.q_rad[j] - q_prev[j]) / dt, a = (v - v_prev[j]) / dt;
            if (v != 0.0) cmd_moving = 1;
            if (fabs(v) / UR5E_JOINT_VEL_LIMIT_RAD_S > r->max_v) r->max_v = fabs(v) / UR5E_JOINT_VEL_LIMIT_RAD_S;
            if (fabs(a) / UR5E_JOINT_ACC_LIMIT_RAD_S2 > r->max_a) r->max_a = fabs(a) / UR5E_JOINT_ACC_LIMIT_RAD_S2;
            q_prev[j] = sp.q_rad[j];
            v_prev[j] = v;
        }
        if (r->estop_tick >= 0 && r->ramp_end_tick < 0 && !cmd_moving) r->ramp_end_tick = t;
        exec_hold_state_t hs = exec_core_hold_state(&g_core);
        if (hs == EXEC_HOLD_AT_REST && r->rest_tick < 0) {
            r->rest_tick = t;
            if (quiet < EXEC_REST_CONFIRM_SETS) r->rest_early++;
        }
        if (hs == EXEC_HOLD_TIMEOUT && r->timeout_tick < 0) r->timeout_tick = t;
        if (hs == EXEC_HOLD_AT_REST || hs == EXEC_HOLD_TIMEOUT) break;
        sim_arm_step(&arm, &sp, (uint16_t)t, dt, &fb);
        if (r->estop_tick >= 0) {
            drift += hc->drift_rad_s * dt;   /* in the measurement: the servo model would cancel it in q */
            fb.q_rad[5] = arm.q[5] + drift;
            fb.qd_rad_s[1] = hc->frame_qd_rad_s;
            if (hc->stale) fb.fresh = 0;
        }
        /* The test's own view of the arm's speed in the feedback the next tick gets. */
        double speed = 0;
        for (int j = 0; j < UR5E_DOF; j++)
            if (fabs(fb.q_rad[j] - meas_prev[j]) / dt > speed) speed = fabs(fb.q_rad[j] - meas_prev[j]) / dt;
        if (fabs(fb.qd_rad_s[1]) > speed) speed = fabs(fb.qd_rad_s[1]);
        memcpy(meas_prev, fb.q_rad, sizeof meas_prev);
        quiet = (!cmd_moving && fb.fresh && speed < EXEC_REST_QD_RAD_S) ? quiet + 1 : 0;
        if (hs == EXEC_HOLD_AT_REST && speed >= EXEC_REST_QD_RAD_S) r->rest_while_moving++;
    }
    r->grip_w = g_core.sp.grip_width_m;
    r->held = g_core.held_piece;
}

static void test_hold_to_rest(void)
{
    hold_result_t r;
    tap_begin("core: hold after an e-stop with the piece held: ramps to zero within limits, AT_REST only after the "
              "measured arm stays below the rest speed, grip kept");
    hold_case_t lag = {.tau_s = 0.02, .drift_rad_s = 0, .frame_qd_rad_s = 0, .stale = 0};
    run_hold_case(&lag, &r);
    CHECK(r.estop_tick > 0, "e-stop never injected");
    CHECK(g_core.fsm.state == FSM_ESTOP, "state %s", fsm_state_name(g_core.fsm.state));
    CHECK(r.ramp_end_tick > r.estop_tick, "the commanded hold never reached zero velocity");
    CHECK(r.rest_tick > r.ramp_end_tick, "at rest (tick %ld) before the ramp ended (tick %ld)", r.rest_tick,
          r.ramp_end_tick);
    CHECK(r.rest_early == 0 && r.rest_while_moving == 0, "AT_REST early (%d) or while moving (%d)", r.rest_early,
          r.rest_while_moving);
    CHECK(r.max_v <= 1.0 && r.max_a <= 1.0, "limits %.4f %.4f", r.max_v, r.max_a);
    CHECK(r.held == 'L' && r.grip_w == 0.02, "grip released: held %c, width %.3f", r.held ? r.held : '-', r.grip_w);
    CHECK(r.rest_tick - r.estop_tick < EXEC_HOLD_MAX_TICKS, "hold to rest took %ld ticks", r.rest_tick - r.estop_tick);
    printf("# lag %.0f ms: e-stop at tick %ld, commanded at rest after %ld ticks, measured at rest after %ld ticks\n",
           lag.tau_s * 1e3, r.estop_tick, r.ramp_end_tick - r.estop_tick, r.rest_tick - r.estop_tick);
    tap_end();

    tap_begin("core: hold never at rest while the measured arm creeps, a velocity frame reports motion, or the "
              "feedback is stale: gives up at EXEC_HOLD_MAX_TICKS");
    const hold_case_t bad[3] = {{.tau_s = 0.005, .drift_rad_s = 2 * EXEC_REST_QD_RAD_S},
                                {.tau_s = 0.005, .frame_qd_rad_s = 2 * EXEC_REST_QD_RAD_S},
                                {.tau_s = 0.005, .stale = 1}};
    const char *what[3] = {"creeping joint 6", "velocity frame", "stale feedback"};
    for (int k = 0; k < 3; k++) {
        run_hold_case(&bad[k], &r);
        CHECK(r.estop_tick > 0 && g_core.fsm.state == FSM_ESTOP, "%s: no e-stop", what[k]);
        CHECK(r.rest_tick < 0, "%s: AT_REST at tick %ld", what[k], r.rest_tick);
        /* hold ticks count from the e-stop's tick (that tick holds already) */
        CHECK(r.timeout_tick == r.estop_tick + EXEC_HOLD_MAX_TICKS - 1, "%s: gave up at tick %ld, e-stop at %ld",
              what[k], r.timeout_tick, r.estop_tick);
    }
    /* The same creep just below the rest speed is at rest. */
    hold_case_t slow = {.tau_s = 0.005, .drift_rad_s = 0.5 * EXEC_REST_QD_RAD_S};
    run_hold_case(&slow, &r);
    CHECK(r.rest_tick > 0 && r.timeout_tick < 0, "creep at half the rest speed: never at rest");
    tap_end();
}

static void test_recorder(void)
{
    tap_begin("flight recorder: keeps the last RECORDER_CAPACITY entries oldest first, dumps them atomically");
    recorder_init(&g_rec);
    for (int i = 0; i < RECORDER_CAPACITY + 500; i++) {
        recorder_entry_t e;
        memset(&e, 0, sizeof e);
        e.tick = i;
        e.q_cmd_rad[0] = i * 0.001;
        recorder_push(&g_rec, &e);
    }
    CHECK(g_rec.count == RECORDER_CAPACITY, "count %d", g_rec.count);
    CHECK(recorder_get(&g_rec, 0)->tick == 500, "oldest %lld", (long long)recorder_get(&g_rec, 0)->tick);
    CHECK(recorder_get(&g_rec, RECORDER_CAPACITY - 1)->tick == RECORDER_CAPACITY + 499, "newest");
    CHECK(recorder_get(&g_rec, RECORDER_CAPACITY) == NULL, "past the end");
    char path[] = "/tmp/exec_recorder_test_XXXXXX";
    int fd = mkstemp(path);
    CHECK(fd >= 0, "mkstemp");
    if (fd >= 0) close(fd);
    CHECK(recorder_dump(&g_rec, path, "test reason") == 0, "dump failed");
    FILE *f = fopen(path, "r");
    int lines = 0, data = 0;
    long long first_tick = -1;
    char buf[2048];
    while (f && fgets(buf, sizeof buf, f)) {
        lines++;
        if (buf[0] != '#') {
            if (data == 0) sscanf(buf, "%lld", &first_tick);
            data++;
        }
    }
    if (f) fclose(f);
    CHECK(data == RECORDER_CAPACITY && lines == RECORDER_CAPACITY + 3 && first_tick == 500,
          "dump has %d lines, %d data, first tick %lld", lines, data, first_tick);
    unlink(path);
    CHECK(recorder_dump(&g_rec, "/nonexistent-dir/x.txt", "r") != 0, "dump into a missing directory succeeded");
    tap_end();
}

int main(void)
{
    test_full_plan(500, 0.0);
    test_full_plan(500, 0.005);
    test_full_plan(1000, 0.010);
    test_pause_on_lines();
    test_hold(EXEC_CMD_ABORT, WPF_SEG_JOINT, FSM_FAULT, EXEC_FAULT_ABORT);
    test_hold(EXEC_CMD_ESTOP, WPF_SEG_LINE, FSM_ESTOP, EXEC_FAULT_ESTOP_COMMAND);
    test_grip_timeout_and_home();
    test_stall_waits_for_rotation();
    test_singular_line_refused();
    test_limit_layer();
    test_blocked_joint_segment();
    test_late_feedback();
    test_hold_to_rest();
    test_recorder();
    return tap_done();
}
