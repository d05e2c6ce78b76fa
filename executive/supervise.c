/* Node and feedback supervision without a bus (supervise.h). */
#include "supervise.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "exec_core.h"
#include "exec_limits.h"
#include "kin/so3.h"
#include "soma/soma.h"

static int set_fault(sup_fault_t *f, int code, int emcy_code, int node, const char *fmt, ...)
{
    va_list ap;
    f->code = code;
    f->emcy_code = emcy_code;
    f->node = node;
    va_start(ap, fmt);
    vsnprintf(f->text, sizeof f->text, fmt, ap);
    va_end(ap);
    return 1;
}

void supervise_init(supervise_t *s, int lockstep, int heartbeat_timeout_ms, int feedback_timeout_ms,
                    int64_t period_ns, int64_t t_start_ns)
{
    *s = (supervise_t){.lockstep = lockstep,
                       .heartbeat_timeout_ms = heartbeat_timeout_ms,
                       .feedback_timeout_ms = feedback_timeout_ms,
                       .period_ns = period_ns,
                       .t_start_ns = t_start_ns};
}

int supervise_feedback_wait_ms(const supervise_t *s, int terminal)
{
    if (!s->started) return EXEC_LOCKSTEP_STARTUP_RETRY_MS;
    if (!terminal || !s->sim_silent) return s->feedback_timeout_ms;
    return (int)(s->period_ns / 1000000LL) + 1;
}

int supervise_feedback_waited(supervise_t *s, int timed_out, uint16_t sync_counter, int terminal, sup_fault_t *f)
{
    if (!timed_out || !s->started) return 0;
    s->sim_silent = 1;
    if (terminal) return 0;
    return set_fault(f, EXEC_FAULT_FEEDBACK_TIMEOUT, 0, UR5E_CAN_NODE_ARM,
                     "lockstep: no complete feedback for SYNC %u within %d ms", (unsigned)sync_counter,
                     s->feedback_timeout_ms);
}

int supervise_nodes(const supervise_t *s, int64_t now_ns, const exec_node_t nodes[EXEC_NODE_TABLE_SIZE],
                    const ur5e_can_emcy_t *emcy, sup_fault_t *f)
{
    if (emcy)
        return set_fault(f, EXEC_FAULT_NODE_EMERGENCY, emcy->error_code, emcy->node_id,
                         "emergency from %s node: code 0x%04x (detail %u, node state %u)",
                         emcy->node_id == UR5E_CAN_NODE_ARM ? "arm" : "gripper", (unsigned)emcy->error_code,
                         (unsigned)emcy->detail, (unsigned)emcy->node_state);
    if (!s->started) return 0;
    static const uint8_t required[2] = {UR5E_CAN_NODE_ARM, UR5E_CAN_NODE_GRIPPER};
    for (int i = 0; i < 2; i++) {
        const exec_node_t *n = &nodes[required[i]];
        const char *name = required[i] == UR5E_CAN_NODE_ARM ? "arm" : "gripper";
        int64_t age_ms = (now_ns - n->last_ns) / 1000000LL;
        if (age_ms > (int64_t)s->heartbeat_timeout_ms)
            return set_fault(f, EXEC_FAULT_HEARTBEAT_LOSS, 0, required[i],
                             "heartbeat of the %s node lost (none for %lld ms, limit %d ms)", name, (long long)age_ms,
                             s->heartbeat_timeout_ms);
        if (n->state == UR5E_CAN_STATE_FAULT || n->state == UR5E_CAN_STATE_ESTOP)
            return set_fault(f, EXEC_FAULT_NODE_EMERGENCY, 0, required[i], "%s node reports state %s", name,
                             n->state == UR5E_CAN_STATE_FAULT ? "FAULT" : "ESTOP");
    }
    return 0;
}

int supervise_feedback(supervise_t *s, int fresh, int terminal, sup_fault_t *f)
{
    if (!fresh && s->started) s->feedback_missing_ticks++;
    if (fresh) s->missing_run = 0;
    else if (s->started) s->missing_run++;
    if (s->missing_run > s->feedback_missing_run_max && !terminal) s->feedback_missing_run_max = s->missing_run;
    if (s->lockstep || s->missing_run <= EXEC_FEEDBACK_MAX_MISSING_TICKS) return 0;
    s->sim_silent = 1;
    if (terminal) return 0;
    return set_fault(f, EXEC_FAULT_FEEDBACK_TIMEOUT, 0, UR5E_CAN_NODE_ARM, "no new feedback for %lld ticks (limit %d)",
                     (long long)s->missing_run, EXEC_FEEDBACK_MAX_MISSING_TICKS);
}

sup_start_t supervise_arm_model(const supervise_t *s, int64_t now_ns, int reported_code, const ur_model_t *plan_model,
                                sup_fault_t *f)
{
    const ur_model_t *arm = ur_model_by_code(reported_code);
    if (arm == plan_model) return SUP_START_GO;
    if (reported_code != 0) {
        set_fault(f, EXEC_FAULT_ARM_MODEL, 0, UR5E_CAN_NODE_ARM,
                  "arm model mismatch: the plan is for a %s but the arm node reports %s%s (code %d); "
                  "plan refused before any motion",
                  plan_model->name, arm ? "a " : "an unknown model", arm ? arm->name : "", reported_code);
        return SUP_START_TIMEOUT;
    }
    if ((now_ns - s->t_start_ns) <= (int64_t)(EXEC_STARTUP_TIMEOUT_S * 1e9)) return SUP_START_WAIT;
    set_fault(f, EXEC_FAULT_ARM_MODEL, 0, UR5E_CAN_NODE_ARM,
              "the arm node did not report its model within %g s (CAN_PROTOCOL.md section 5); the plan is for a %s",
              EXEC_STARTUP_TIMEOUT_S, plan_model->name);
    return SUP_START_TIMEOUT;
}

sup_start_t supervise_startup(supervise_t *s, int64_t now_ns, const exec_node_t nodes[EXEC_NODE_TABLE_SIZE],
                              int fb_valid, sup_fault_t *f, char *why, size_t why_len)
{
    const exec_node_t *a = &nodes[UR5E_CAN_NODE_ARM], *g = &nodes[UR5E_CAN_NODE_GRIPPER];
    if (s->started) return SUP_START_WAIT;
    if (fb_valid && a->last_ns != 0 && g->last_ns != 0 && a->state == UR5E_CAN_STATE_READY &&
        g->state == UR5E_CAN_STATE_READY) {
        s->started = 1;
        return SUP_START_GO;
    }
    if ((now_ns - s->t_start_ns) <= (int64_t)(EXEC_STARTUP_TIMEOUT_S * 1e9)) return SUP_START_WAIT;
    snprintf(why, why_len, "%s%s%s", a->last_ns ? "" : "no arm heartbeat; ", g->last_ns ? "" : "no gripper heartbeat; ",
             fb_valid ? "" : "no feedback");
    set_fault(f, EXEC_FAULT_FEEDBACK_TIMEOUT, 0, 0, "start-up timeout: nodes not ready");
    s->started = 1;
    return SUP_START_TIMEOUT;
}

/* ---------------------------------------------------------------- contact */

static const double G_BASE_M_S2[3] = {0.0, 0.0, -UR5E_GRAVITY_M_S2};   /* the base stands upright */

int supervise_contact_init(supervise_contact_t *m, const ur_model_t *arm, double dt_s)
{
    gripper_params_t gp;
    double T_ft[16];
    memset(m, 0, sizeof *m);
    gripper_params_default(&gp);
    if (ur_dyn_model_init(&m->bare, arm) != 0 || ur5e_dyn_add_gripper(&m->bare, &gp) != 0) return -1;
    m->model = m->bare;
    gripper_tcp_in_flange(&gp, T_ft);
    for (int a = 0; a < 3; a++) m->tcp_in_flange_m[a] = T_ft[4 * a + 3];
    memcpy(m->T_flange_tcp, T_ft, sizeof m->T_flange_tcp);
    m->dt_s = dt_s;
    return 0;
}

/* The held piece as a point mass at the TCP (its centre is within a cell
 * of it: < 0.02 N m at the wrists), cells of the default edge. */
static void contact_payload(supervise_contact_t *m, char held)
{
    const soma_piece_t *p = held ? soma_piece(held) : NULL;
    m->model = m->bare;
    m->held = held;
    if (p)
        ur5e_dyn_add_to_flange(&m->model, soma_piece_mass_kg(p, SOMA_CUBE_EDGE_DEFAULT_M, SOMA_DENSITY_KG_M3),
                               m->tcp_in_flange_m, NULL);
}

static double contact_joint_bound(int j)
{
    return j < 3 ? EXEC_CONTACT_RESIDUAL_BASE_N_M : EXEC_CONTACT_RESIDUAL_WRIST_N_M;
}

/* The residual against its bounds (> 1: over): as a TCP wrench, sideways
 * force, vertical force (a piece set down bears on what is under it) and
 * moment; joint by joint if that solve failed. Updates the maxima. */
static double contact_ratio(supervise_contact_t *m)
{
    double ratio = 0.0;
    for (int i = 0; i < UR5E_DOF; i++) {
        const double a = fabs(m->residual_n_m[i]);
        if (a > m->residual_max_n_m[i]) m->residual_max_n_m[i] = a;
        if (!m->wrench_valid && a / contact_joint_bound(i) > ratio) ratio = a / contact_joint_bound(i);
    }
    if (!m->wrench_valid) return ratio;
    const double *w = m->wrench;
    const double fxy = hypot(w[0], w[1]), fz = fabs(w[2]), mom = sqrt(w[3] * w[3] + w[4] * w[4] + w[5] * w[5]);
    if (fxy > m->force_xy_max_n) m->force_xy_max_n = fxy;
    if (fz > m->force_z_max_n) m->force_z_max_n = fz;
    if (mom > m->moment_max_n_m) m->moment_max_n_m = mom;
    const double part[3] = {fxy, fz, mom};
    const int li = m->window_judged - 1;
    for (int k = 0; k < 3; k++) {
        if (part[k] > m->peak[li][k]) m->peak[li][k] = part[k];
        const double both = part[k] < m->prev_part[k] ? part[k] : m->prev_part[k];
        if (m->prev_level == m->window_judged && both > m->sustained[li][k]) m->sustained[li][k] = both;
        m->prev_part[k] = part[k];
    }
    m->prev_level = m->window_judged;
    const int free = m->window_judged == SUP_CONTACT_FREE, zone = m->window_judged == SUP_CONTACT_ZONE;
    double bxy = free ? EXEC_CONTACT_FREE_FORCE_XY_N : EXEC_CONTACT_FORCE_XY_N;
    double bz = free ? EXEC_CONTACT_FREE_FORCE_Z_N : EXEC_CONTACT_FORCE_Z_N;
    double bm = free ? EXEC_CONTACT_FREE_MOMENT_N_M : EXEC_CONTACT_MOMENT_N_M;
    if (zone) {   /* the support's vertical force under the piece, its drag and its moment about the TCP */
        const double press_n = fz < EXEC_CONTACT_ZONE_FORCE_Z_N ? fz : EXEC_CONTACT_ZONE_FORCE_Z_N;
        bz = EXEC_CONTACT_ZONE_FORCE_Z_N;
        bxy = EXEC_CONTACT_FORCE_XY_N + press_n * EXEC_CONTACT_ZONE_DRAG_RATIO;
        bm = EXEC_CONTACT_ZONE_MOMENT_N_M + press_n * EXEC_CONTACT_ZONE_LEVER_M;
    }
    ratio = fxy / bxy;
    if (fz / bz > ratio) ratio = fz / bz;
    if (mom / bm > ratio) ratio = mom / bm;
    return ratio;
}

/* Residual of the effort sample at counter n against the window (n0, n];
 * 0, or -1 when a tick of the window is missing. */
static int contact_residual(supervise_contact_t *m, const exec_feedback_t *fb, uint16_t n0, uint16_t n)
{
    const int len = (uint16_t)(n - n0);
    double mean[UR5E_DOF] = {0}, acc[UR5E_DOF], tin[UR5E_DOF];
    static const double zero[3] = {0.0, 0.0, 0.0};
    if (len <= 0 || len >= EXEC_CONTACT_HISTORY) return -1;
    m->window_judged = SUP_CONTACT_FREE;
    for (int k = 1; k <= len; k++) {
        const uint16_t c = (uint16_t)(n0 + k);
        const int s = c % EXEC_CONTACT_HISTORY;
        if (!m->valid[s] || m->ctr[s] != c) return -1;
        if (m->judged[s] < m->window_judged) m->window_judged = m->judged[s];
        for (int i = 0; i < UR5E_DOF; i++) mean[i] += m->tau_gv[s][i] / len;
    }
    const int mid = (uint16_t)(n0 + (len + 1) / 2) % EXEC_CONTACT_HISTORY;
    /* the window's mean acceleration from the velocities of its first and last ticks */
    const int s0 = n0 % EXEC_CONTACT_HISTORY, s1 = n % EXEC_CONTACT_HISTORY;
    if (!m->valid[s0] || m->ctr[s0] != n0) return -1;
    for (int i = 0; i < UR5E_DOF; i++) acc[i] = (m->qd[s1][i] - m->qd[s0][i]) / (len * m->dt_s);
    ur5e_inverse_dynamics(&m->model, m->q[mid], NULL, acc, zero, tin);
    for (int i = 0; i < UR5E_DOF; i++) m->residual_n_m[i] = fb->effort_nm[i] - mean[i] - tin[i];
    /* the TCP wrench that explains it (tau = J^T w), damped least squares
     * w = (J J^T + lambda^2 I)^-1 J tau: near a singularity a small joint
     * residual would read as a large force along the direction the arm
     * cannot push in */
    double J[36], A[36], b[6];
    ur_jacobian(m->model.arm, m->q[mid], m->T_flange_tcp, J);
    for (int a = 0; a < 6; a++) {
        b[a] = 0.0;
        for (int k = 0; k < 6; k++) b[a] += J[6 * a + k] * m->residual_n_m[k];
        for (int c = 0; c < 6; c++) {
            double v = a == c ? EXEC_CONTACT_DLS_LAMBDA * EXEC_CONTACT_DLS_LAMBDA : 0.0;
            for (int k = 0; k < 6; k++) v += J[6 * a + k] * J[6 * c + k];
            A[6 * a + c] = v;
        }
    }
    m->wrench_valid = kin_solve6(A, b, m->wrench) == 0;
    return 0;
}

int supervise_contact(supervise_contact_t *m, const exec_feedback_t *fb, char held_piece, int judge, sup_fault_t *f)
{
    if (held_piece != m->held) contact_payload(m, held_piece);
    if (fb->valid && fb->fresh) {
        const int s = fb->counter % EXEC_CONTACT_HISTORY;
        double qd[UR5E_DOF];
        const int ok = m->have_prev && (uint16_t)(fb->counter - m->ctr_prev) == 1;
        for (int i = 0; i < UR5E_DOF; i++) qd[i] = ok ? (fb->q_rad[i] - m->q_prev[i]) / m->dt_s : 0.0;
        ur5e_inverse_dynamics(&m->model, fb->q_rad, qd, NULL, G_BASE_M_S2, m->tau_gv[s]);
        memcpy(m->qd[s], qd, sizeof m->qd[s]);
        memcpy(m->q[s], fb->q_rad, sizeof m->q[s]);
        m->ctr[s] = fb->counter;
        m->valid[s] = (uint8_t)ok;
        m->judged[s] = (uint8_t)judge;
        memcpy(m->q_prev, fb->q_rad, sizeof m->q_prev);
        m->ctr_prev = fb->counter;
        m->have_prev = 1;
    }
    if (fb->effort_seq == m->eff_seq) return 0;
    m->eff_seq = fb->effort_seq;
    m->detection = SUP_CONTACT_DETECTION_ON;
    const int have_window = m->have_eff_prev && contact_residual(m, fb, m->eff_ctr_prev, fb->effort_counter) == 0;
    const double span_s = (uint16_t)(fb->effort_counter - m->eff_ctr_prev) * m->dt_s;
    m->eff_ctr_prev = fb->effort_counter;
    m->have_eff_prev = 1;
    if (!have_window) {
        m->windows_skipped++;
        m->prev_level = SUP_CONTACT_OFF;
        return 0;
    }
    if (!m->window_judged) {
        m->over_s = 0.0;
        m->prev_level = SUP_CONTACT_OFF;
        return 0;
    }
    m->samples++;
    const double ratio = contact_ratio(m);
    if (ratio > m->ratio_max) m->ratio_max = ratio;
    if (ratio <= 1.0) {
        m->over_s = 0.0;
        return 0;
    }
    m->over_s += span_s;
    if (m->over_s < EXEC_CONTACT_PERSIST_S && ratio < EXEC_CONTACT_IMMEDIATE_RATIO) return 0;
    const double *r = m->residual_n_m, *w = m->wrench;
    int jmax = 0;
    for (int i = 1; i < UR5E_DOF; i++)
        if (fabs(r[i]) / contact_joint_bound(i) > fabs(r[jmax]) / contact_joint_bound(jmax)) jmax = i;
    return set_fault(f, EXEC_FAULT_CONTACT, 0, UR5E_CAN_NODE_ARM,
                     "contact: joint %d external torque %+.2f N m, TCP force %+.1f %+.1f %+.1f N (%.1f of its bound) "
                     "for %.0f ms; residual J1..J6 %+.2f %+.2f %+.2f %+.2f %+.2f %+.2f N m; held piece %c",
                     jmax + 1, r[jmax], w[0], w[1], w[2], ratio, m->over_s * 1e3, r[0], r[1], r[2], r[3], r[4], r[5],
                     m->held ? m->held : '-');
}

int supervise_contact_efforts(supervise_contact_t *m, int started)
{
    if (!started || m->detection != SUP_CONTACT_DETECTION_WAITING) return 0;
    m->no_effort_s += m->dt_s;
    if (m->no_effort_s < EXEC_CONTACT_NO_EFFORT_S) return 0;
    m->detection = SUP_CONTACT_DETECTION_OFF_NO_EFFORTS;
    return 1;
}

/* A line's tick in one of its contact zones: the first zone_start_m, the
 * last zone_end_m, and the settling at the target after it. */
static int line_in_zone(const exec_core_t *c)
{
    const traj_seg_t *ts = &c->traj->seg[c->seg];
    const double done_m = c->s * c->line.length_m;
    if (ts->zone_end_m > 0.0 && (c->settling || c->line.length_m - done_m <= ts->zone_end_m)) return 1;
    return ts->zone_start_m > 0.0 && done_m <= ts->zone_start_m;
}

int supervise_contact_judged(const exec_core_t *c)
{
    if (c->fsm.state != FSM_RUNNING && c->fsm.state != FSM_PAUSED) return SUP_CONTACT_OFF;
    if (c->seg < 0 || c->seg >= c->plan->num_segments) return SUP_CONTACT_OFF;
    switch (c->plan->segments[c->seg].kind) {
    case WPF_SEG_JOINT: return SUP_CONTACT_FREE;
    case WPF_SEG_GRIP: return SUP_CONTACT_OFF;
    case WPF_SEG_LINE: return line_in_zone(c) ? SUP_CONTACT_ZONE : SUP_CONTACT_NEAR;
    default: return SUP_CONTACT_ZONE;   /* pick / place: at rest where the piece meets its support */
    }
}
