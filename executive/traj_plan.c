/* The plan's timing that runs: every joint and line segment through the
 * trajectory core (common/traj), at load; the old trapezoids beside it for
 * comparison (traj.c), built for --check only. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "exec_limits.h"
#include "kin/gripper.h"
#include "traj.h"

void traj_joint_limits(const traj_plan_t *tp, tc_limits_t *lim)
{
    lim->dim = UR5E_DOF;
    for (int j = 0; j < UR5E_DOF; j++) {
        lim->vel[j] = tp->vel_max_rad_s[j];
        lim->acc[j] = tp->acc_max_rad_s2[j];
        lim->jerk[j] = tp->jerk_max_rad_s3[j];
        lim->dev[j] = TC_BLEND_DEV_RAD;
    }
}

int traj_joint_pieces(traj_plan_t *tp, const wpf_plan_t *plan, int i, const double q_start[UR5E_DOF])
{
    const wpf_segment_t *s = &plan->segments[i];
    traj_seg_t *ts = &tp->seg[i];
    static double wp[WPF_MAX_WAYPOINTS + 1][TC_MAX_DOF];   /* not re-entrant: load time and segment entry */
    if (s->kind != WPF_SEG_JOINT || ts->first_piece < 0 || s->num_waypoints + 1 > WPF_MAX_WAYPOINTS + 1) return -1;
    memcpy(wp[0], q_start, sizeof wp[0]);
    for (int w = 0; w < s->num_waypoints; w++) memcpy(wp[w + 1], plan->waypoints_rad[s->first_waypoint + w], sizeof wp[0]);
    tc_limits_t lim;
    traj_joint_limits(tp, &lim);
    /* Interior waypoints are blended: a joint segment has no grip or event inside. */
    int rc = tc_joint_build((const double(*)[TC_MAX_DOF])wp, s->num_waypoints + 1, NULL, &lim,
                            &tp->pieces[ts->first_piece], ts->cap_pieces, &ts->num_pieces, &ts->duration_s);
    if (rc != TC_OK) return -1;
    ts->stops = 0;
    for (int k = 0; k < ts->num_pieces; k++) ts->stops += tp->pieces[ts->first_piece + k].stop_end;
    return 0;
}

void traj_line_zones(const wpf_plan_t *plan, int i, int *zone_start, int *zone_end)
{
    const int given = plan->segments[i].contact;
    if (given != WPF_CONTACT_UNSET) {   /* the planner said which end is near a piece */
        *zone_start = (given & WPF_CONTACT_START) != 0;
        *zone_end = (given & WPF_CONTACT_END) != 0;
        return;
    }
    /* The commanded opening before segment i+1: the last grip at or before i. */
    double w_before = -1.0;
    for (int k = i; k >= 0 && w_before < 0.0; k--)
        if (plan->segments[k].kind == WPF_SEG_GRIP) w_before = plan->segments[k].width_m;
    *zone_start = 0;
    *zone_end = 0;
    if (i > 0) {
        wpf_seg_kind_t pk = plan->segments[i - 1].kind;
        *zone_start = pk == WPF_SEG_GRIP || pk == WPF_SEG_PICK || pk == WPF_SEG_PLACE;
    }
    if (i + 1 < plan->num_segments) {
        const wpf_segment_t *n = &plan->segments[i + 1];
        *zone_end = n->kind == WPF_SEG_PICK || n->kind == WPF_SEG_PLACE ||
                    (n->kind == WPF_SEG_GRIP && (w_before < 0.0 || n->width_m < w_before));
    }
}

int traj_line_pieces(traj_plan_t *tp, const wpf_plan_t *plan, int i, double length_m, double angle_rad,
                     const double dq_ds_max[UR5E_DOF])
{
    const wpf_segment_t *s = &plan->segments[i];
    traj_seg_t *ts = &tp->seg[i];
    const double F = tp->speed_scale;
    if (s->kind != WPF_SEG_LINE || ts->first_piece < 0 || !isfinite(length_m) || !isfinite(angle_rad)) return -1;
    int zs, ze;
    traj_line_zones(plan, i, &zs, &ze);
    /* The plan's speed is the transit speed; the zones run at the zone speed or slower. */
    const double v_m_s = s->speed_m_s * F;
    const double vz_m_s = (TC_CONTACT_ZONE_M_S < s->speed_m_s ? TC_CONTACT_ZONE_M_S : s->speed_m_s) * F;
    tc_limits_t lim = {.dim = 1, .vel = {INFINITY}, .acc = {INFINITY}, .jerk = {INFINITY}, .dev = {0.0}};
    if (length_m > 0.0) {
        lim.vel[0] = v_m_s / length_m;
        lim.acc[0] = TC_LINE_ACC_M_S2 * F * F / length_m;
        lim.jerk[0] = TC_LINE_JERK_M_S3 * F * F * F / length_m;
    }
    if (angle_rad > 0.0) {
        lim.vel[0] = fmin(lim.vel[0], TC_LINE_ROT_VEL_RAD_S * F / angle_rad);
        lim.acc[0] = fmin(lim.acc[0], TC_LINE_ROT_ACC_RAD_S2 * F * F / angle_rad);
        lim.jerk[0] = fmin(lim.jerk[0], TC_LINE_ROT_JERK_RAD_S3 * F * F * F / angle_rad);
    }
    /* Joint space: |dq/ds| s' within a fraction of the joint velocity limit,
     * and of acceleration and jerk (the curvature terms d2q/ds2 s'^2 take the rest). */
    for (int j = 0; j < UR5E_DOF; j++) {
        if (!(dq_ds_max[j] > 0.0)) continue;
        lim.vel[0] = fmin(lim.vel[0], EXEC_LINE_JOINT_LIMIT_FRACTION * tp->vel_max_rad_s[j] / dq_ds_max[j]);
        lim.acc[0] = fmin(lim.acc[0], EXEC_LINE_JOINT_LIMIT_FRACTION * tp->acc_max_rad_s2[j] / dq_ds_max[j]);
        lim.jerk[0] = fmin(lim.jerk[0], EXEC_LINE_JOINT_LIMIT_FRACTION * tp->jerk_max_rad_s3[j] / dq_ds_max[j]);
    }
    if (!isfinite(lim.vel[0])) {   /* start == target: a short, trivial profile */
        lim.vel[0] = lim.acc[0] = lim.jerk[0] = 1.0;
        zs = ze = 0;
    }
    ts->zone_start_m = zs && length_m > 0.0 ? TC_CONTACT_ZONE_M : 0.0;
    ts->zone_end_m = ze && length_m > 0.0 ? TC_CONTACT_ZONE_M : 0.0;
    ts->zone_speed_m_s = vz_m_s;
    ts->transit_m_s = v_m_s;
    const double L = length_m > 0.0 ? length_m : 1.0;
    int rc = tc_line_build(ts->zone_start_m / L, ts->zone_end_m / L, length_m > 0.0 ? vz_m_s / L : lim.vel[0], &lim,
                           &tp->pieces[ts->first_piece], ts->cap_pieces, &ts->num_pieces, &ts->duration_s);
    /* The old timing: a trapezoid at the plan's speed, EXEC_LINE_ACC_M_S2 and the rotation limits. */
    double sv = INFINITY, sa = INFINITY;
    if (length_m > 0.0) {
        sv = s->speed_m_s * F / length_m;
        sa = EXEC_LINE_ACC_M_S2 * F * F / length_m;
    }
    if (angle_rad > 0.0) {
        sv = fmin(sv, EXEC_LINE_ROT_VEL_RAD_S * F / angle_rad);
        sa = fmin(sa, EXEC_LINE_ROT_ACC_RAD_S2 * F * F / angle_rad);
    }
    sprofile_t old;
    ts->trapezoid_s = isfinite(sv) && sprofile_move(&old, 0.0, 1.0, sv, sa) == 0 ? old.duration : 0.0;
    ts->stops = 1;
    return rc == TC_OK ? 0 : -1;
}

int traj_plan_time(const wpf_plan_t *plan, const double vel_max_rad_s[UR5E_DOF],
                   const double acc_max_rad_s2[UR5E_DOF], const double jerk_max_rad_s3[UR5E_DOF],
                   double speed_scale, traj_plan_t *tp, wpf_error_t *err)
{
    memcpy(tp->vel_max_rad_s, vel_max_rad_s, sizeof tp->vel_max_rad_s);
    memcpy(tp->acc_max_rad_s2, acc_max_rad_s2, sizeof tp->acc_max_rad_s2);
    memcpy(tp->jerk_max_rad_s3, jerk_max_rad_s3, sizeof tp->jerk_max_rad_s3);
    tp->speed_scale = speed_scale;
    tp->num_pieces = 0;
    tp->num_intervals = 0;   /* the old table: traj_plan_trapezoids, for --check only */
    tp->joint_duration_s = 0.0;
    double q_prev[UR5E_DOF];
    memcpy(q_prev, plan->home_rad, sizeof q_prev);
    for (int i = 0; i < plan->num_segments; i++) {
        const wpf_segment_t *s = &plan->segments[i];
        traj_seg_t *ts = &tp->seg[i];
        memset(ts, 0, sizeof *ts);
        ts->first_piece = -1;
        tp->first_interval[i] = -1;
        int cap = s->kind == WPF_SEG_JOINT ? TC_JOINT_PIECES_MAX(s->num_waypoints + 1)
                  : s->kind == WPF_SEG_LINE ? TC_LINE_PIECES_MAX
                                            : 0;
        if (cap == 0) continue;
        if (tp->num_pieces + cap > TRAJ_MAX_PIECES) {   /* cannot happen: TRAJ_MAX_PIECES covers the parser's capacities */
            return wpf_error_set(err, s->line, 1, "too many trajectory pieces: TRAJ_MAX_PIECES = %d", TRAJ_MAX_PIECES);
        }
        ts->first_piece = tp->num_pieces;
        ts->cap_pieces = cap;
        tp->num_pieces += cap;
        if (s->kind == WPF_SEG_JOINT) {
            if (traj_joint_pieces(tp, plan, i, q_prev) != 0) {
                return wpf_error_set(err, s->line, 1, "cannot time this joint segment (common/traj)");
            }
            tp->joint_duration_s += ts->duration_s;
            memcpy(q_prev, plan->waypoints_rad[s->first_waypoint + s->num_waypoints - 1], sizeof q_prev);
        } else {
            memcpy(q_prev, s->q_target_rad, sizeof q_prev);
        }
    }
    return 0;
}

int traj_plan_trapezoids(const wpf_plan_t *plan, traj_plan_t *tp, wpf_error_t *err)
{
    if (traj_plan_build(plan, tp->vel_max_rad_s, tp->acc_max_rad_s2, tp, err) != 0) return -1;
    for (int i = 0; i < plan->num_segments; i++) {
        const wpf_segment_t *s = &plan->segments[i];
        if (s->kind != WPF_SEG_JOINT) continue;
        const traj_interval_t *iv = &tp->intervals[tp->first_interval[i]];
        tp->seg[i].trapezoid_s = 0.0;
        for (int w = 0; w < s->num_waypoints; w++) tp->seg[i].trapezoid_s += iv[w].profile.duration;
    }
    return 0;
}

void traj_totals(const traj_plan_t *tp, const wpf_plan_t *plan, double *new_s, double *old_s)
{
    *new_s = *old_s = 0.0;
    for (int i = 0; i < plan->num_segments; i++) {
        *new_s += tp->seg[i].duration_s;
        *old_s += tp->seg[i].trapezoid_s;
    }
}

/* Grip i's predicted duration alone [s], and what it adds to the robot time:
 * an overlapped grip only what outlasts the joint transit it runs in. */
static void grip_cost(const traj_plan_t *tp, const wpf_plan_t *plan, int i, double *w, int holding, double *alone_s,
                      double *added_s)
{
    const wpf_segment_t *s = &plan->segments[i];
    *alone_s = fabs(s->width_m - *w) / EXEC_GRIP_PREDICT_M_S + EXEC_GRIP_PREDICT_SETTLE_S;
    *w = s->width_m;
    *added_s = wpf_grip_overlaps(plan, i, holding) ? fmax(0.0, *alone_s - tp->seg[i + 1].duration_s) : *alone_s;
}

double traj_grip_estimate(const traj_plan_t *tp, const wpf_plan_t *plan)
{
    /* The gripper starts open at its largest width (the sim's start). */
    gripper_params_t gp;
    gripper_params_default(&gp);
    double w = gp.width_max_m, t = 0.0;
    int holding = 0;
    for (int i = 0; i < plan->num_segments; i++) {
        const wpf_segment_t *s = &plan->segments[i];
        if (s->kind == WPF_SEG_PICK) holding = 1;
        if (s->kind == WPF_SEG_PLACE) holding = 0;
        if (s->kind != WPF_SEG_GRIP) continue;
        double alone, added;
        grip_cost(tp, plan, i, &w, holding, &alone, &added);
        t += added;
    }
    return t;
}

/* Append printf output to buf at *len (bounded). */
static void jprintf(char *buf, size_t cap, size_t *len, const char *fmt, ...) __attribute__((format(printf, 4, 5)));
static void jprintf(char *buf, size_t cap, size_t *len, const char *fmt, ...)
{
    if (*len >= cap) return;
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(buf + *len, cap - *len, fmt, ap);
    va_end(ap);
    *len = n < 0 ? cap : *len + (size_t)n;
}

int traj_timing_json(const traj_plan_t *tp, const wpf_plan_t *plan, char *buf, size_t cap, size_t *len_out)
{
    size_t len = 0;
    double motion_s, old_s;
    traj_totals(tp, plan, &motion_s, &old_s);
    const double grips_s = traj_grip_estimate(tp, plan);
    jprintf(buf, cap, &len,
            "{\n  \"predicted_robot_time_s\": %.6f,\n  \"motion_s\": %.6f,\n  \"grips_estimated_s\": %.6f,\n"
            "  \"trapezoid_robot_time_s\": %.6f,\n  \"segments\": [\n",
            motion_s + grips_s, motion_s, grips_s, old_s + grips_s);
    gripper_params_t gp;
    gripper_params_default(&gp);
    double w = gp.width_max_m, alone = 0.0;
    int holding = 0;
    for (int i = 0; i < plan->num_segments; i++) {
        const wpf_segment_t *s = &plan->segments[i];
        const traj_seg_t *ts = &tp->seg[i];
        double dur = ts->duration_s, old = ts->trapezoid_s;
        if (s->kind == WPF_SEG_PICK) holding = 1;
        if (s->kind == WPF_SEG_PLACE) holding = 0;
        if (s->kind == WPF_SEG_GRIP) {
            grip_cost(tp, plan, i, &w, holding, &alone, &dur);
            old = alone;
        }
        jprintf(buf, cap, &len, "    {\"kind\": \"%s\", \"plan_line\": %d, \"duration_s\": %.6f, \"trapezoid_s\": %.6f",
                wpf_seg_kind_name(s->kind), s->line, dur, old);
        if (s->kind == WPF_SEG_JOINT)
            jprintf(buf, cap, &len, ", \"stop_start\": true, \"stop_end\": true, \"stops\": %d, \"waypoints\": %d",
                    ts->stops, s->num_waypoints);
        if (s->kind == WPF_SEG_LINE)
            jprintf(buf, cap, &len,
                    ", \"stop_start\": true, \"stop_end\": true, \"transit_m_s\": %.6f, \"zone_start_m\": %.6f, "
                    "\"zone_end_m\": %.6f, \"zone_m_s\": %.6f",
                    ts->transit_m_s, ts->zone_start_m, ts->zone_end_m, ts->zone_speed_m_s);
        if (s->kind == WPF_SEG_GRIP)
            jprintf(buf, cap, &len, ", \"stop_start\": true, \"stop_end\": true, \"grip_s\": %.6f, \"overlapped\": %s", alone,
                    wpf_grip_overlaps(plan, i, holding) ? "true" : "false");
        jprintf(buf, cap, &len, "}%s\n", i + 1 < plan->num_segments ? "," : "");
    }
    jprintf(buf, cap, &len, "  ]\n}\n");
    if (len >= cap) return -1;
    *len_out = len;
    return 0;
}
