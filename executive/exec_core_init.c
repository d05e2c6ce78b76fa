/* Plan load for the executive's core (exec_core.h): every line segment
 * checked against the kinematics, the joint segments timed (traj.c), the
 * state set up before the first tick. */
#include "exec_core.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "exec_limits.h"
#include "kin/gripper.h"

/* Planned start of each line segment and its continuous IK branch along the
 * line: the controller follows a continuous branch, so the plan is refused
 * when none exists or when it passes near a singularity. */
static int validate_line(exec_core_t *c, const wpf_segment_t *seg, const double q_start[UR5E_DOF],
                         double dq_ds_max[UR5E_DOF], wpf_error_t *err)
{
    memset(dq_ds_max, 0, sizeof(double) * UR5E_DOF);
    double T0[16], T1[16], T_tcp_flange[16];
    line_ref_t lr;
    jctrl_tcp_pose(&c->jc, q_start, T0);
    wpf_line_target(seg, T1);
    kin_mat_inv(c->jc.T_flange_tcp, T_tcp_flange);
    if (line_ref_init(&lr, T0, T1, seg->speed_m_s) != 0) {
        return wpf_error_set(err, seg->line, 1, "line segment: non-finite start or target pose");
    }
    /* Walk from the start (the planned configuration) to the target. */
    double q_prev[UR5E_DOF];
    memcpy(q_prev, q_start, sizeof q_prev);
    for (int i = 0; i <= EXEC_LINE_CHECK_SAMPLES; i++) {
        double s = (double)i / EXEC_LINE_CHECK_SAMPLES, T_ref[16], tw[6], T_fl[16], q[UR5E_DOF];
        line_ref_eval(&lr, s, 0.0, T_ref, tw);
        kin_mat_mul(T_ref, T_tcp_flange, T_fl);
        if (ur_ik_nearest(c->jc.model, T_fl, q_prev, q) != 0) {
            return wpf_error_set(err, seg->line, 1,
                                 "line segment not reachable along its length: no IK solution within the limits at s = %.3f",
                                 s);
        }
        double step = 0.0;
        for (int j = 0; j < UR5E_DOF; j++) {
            if (fabs(q[j] - q_prev[j]) > step) step = fabs(q[j] - q_prev[j]);
            /* |dq/ds| along the line: the line's profile keeps the joints within their limits. */
            double d = fabs(q[j] - q_prev[j]) * EXEC_LINE_CHECK_SAMPLES;
            if (d > dq_ds_max[j]) dq_ds_max[j] = d;
        }
        if (step > EXEC_LINE_CHECK_MAX_STEP_RAD) {
            return wpf_error_set(err, seg->line, 1,
                                 "line segment needs a joint jump of %.3g rad at s = %.3f (no continuous IK branch from its "
                                 "start; expected at most %g rad per 1/%d of the line)",
                                 step, s, EXEC_LINE_CHECK_MAX_STEP_RAD, EXEC_LINE_CHECK_SAMPLES);
        }
        double sig = jctrl_sigma_min(&c->jc, q);
        if (sig < EXEC_LINE_SIGMA_ACCEPT) {
            return wpf_error_set(err, seg->line, 1,
                                 "singular target: line segment passes near a singularity at s = %.3f (sigma_min %.3g, "
                                 "expected at least %g)",
                                 s, sig, EXEC_LINE_SIGMA_ACCEPT);
        }
        memcpy(q_prev, q, sizeof q_prev);
    }
    /* The branch followed must end at the planner's q. */
    double dmax = 0.0;
    for (int j = 0; j < UR5E_DOF; j++)
        if (fabs(q_prev[j] - seg->q_target_rad[j]) > dmax) dmax = fabs(q_prev[j] - seg->q_target_rad[j]);
    if (dmax > 1e-3) {
        return wpf_error_set(err, seg->q_line, 1,
                             "line segment's q is not on the IK branch reached continuously from its start (differs by %.3g rad)",
                             dmax);
    }
    return 0;
}

/* Duration of the rate ramp of a pause or resume: the trajectory time is
 * slowed, q(tau(t)), so a setpoint's acceleration is r^2 a + r' v and its
 * jerk r^3 j + 3 r r' a + r'' v with the planned v, a, j: the ramp is long
 * enough that these stay within the limit layer's limits (checked on a grid
 * of the ramp, worst case of every term). */
static double pause_ramp_time(const exec_core_t *c)
{
    const double F = c->speed_scale, rho = 0.5;
    /* the worst joint: the largest planned speed against its acceleration limit */
    int w = 0;
    for (int k = 1; k < UR5E_DOF; k++)
        if (c->limits.qd_max_rad_s[k] / c->limits.qdd_max_rad_s2[k] >
            c->limits.qd_max_rad_s[w] / c->limits.qdd_max_rad_s2[w])
            w = k;
    const double v = EXEC_PLAN_LIMIT_FRACTION * c->limits.qd_max_rad_s[w] * F;
    const double a = EXEC_PLAN_LIMIT_FRACTION * c->limits.qdd_max_rad_s2[w] * F * F;
    const double j = EXEC_PLAN_LIMIT_FRACTION * c->limits.qddd_max_rad_s3[w] * F * F * F;
    const double a_lim = c->limits.qdd_max_rad_s2[w], j_lim = c->limits.qddd_max_rad_s3[w];
    for (int k = 1; k <= EXEC_PAUSE_RAMP_STEPS; k++) {
        const double T = k * EXEC_PAUSE_RAMP_STEP_S;
        int ok = 1;
        for (int i = 0; i <= 100 && ok; i++) {
            const double u = i / 100.0;
            const double r = 1.0 - tc_shape(rho, u);
            const double dr = (u <= 0.5 ? 4.0 * u : 4.0 * (1.0 - u)) / T;   /* g' of rho = 1/2 */
            const double ddr = 4.0 / (T * T);                                 /* |g''| of rho = 1/2 */
            if (r * r * a + dr * v > a_lim || r * r * r * j + 3.0 * r * dr * a + ddr * v > j_lim) ok = 0;
        }
        if (ok) return T;
    }
    return EXEC_PAUSE_RAMP_STEPS * EXEC_PAUSE_RAMP_STEP_S;
}

void exec_plan_limits(const ur_model_t *arm, double speed_scale, double vel_max_rad_s[UR5E_DOF],
                      double acc_max_rad_s2[UR5E_DOF], double jerk_max_rad_s3[UR5E_DOF])
{
    /* Speed scale: velocity x F, acceleration x F^2 is the same trajectory
     * played 1/F times slower (q(t) becomes q(F t)). */
    const double F = speed_scale;
    for (int j = 0; j < UR5E_DOF; j++) {
        vel_max_rad_s[j] = EXEC_PLAN_LIMIT_FRACTION * arm->qd_max_rad_s[j] * F;
        acc_max_rad_s2[j] = EXEC_PLAN_LIMIT_FRACTION * arm->qdd_max_rad_s2[j] * F * F;
        jerk_max_rad_s3[j] = EXEC_PLAN_LIMIT_FRACTION * arm->qddd_max_rad_s3[j] * F * F * F;
    }
}

int exec_core_init(exec_core_t *c, const wpf_plan_t *plan, traj_plan_t *traj, double dt, wpf_error_t *err)
{
    return exec_core_init_scaled(c, plan, traj, dt, 1.0, err);
}

int exec_core_init_scaled(exec_core_t *c, const wpf_plan_t *plan, traj_plan_t *traj, double dt, double speed_scale,
                          wpf_error_t *err)
{
    memset(c, 0, sizeof *c);
    if (!(speed_scale > 0.0 && speed_scale <= 1.0)) {   /* also NaN */
        return wpf_error_set(err, 0, 0, "speed scale %g outside (0, 1]", speed_scale);
    }
    c->plan = plan;
    c->traj = traj;
    c->dt = dt;
    c->speed_scale = speed_scale;
    c->seg = -1;
    fsm_init(&c->fsm);

    double T_ft[16];
    wpf_tcp_transform(plan, T_ft);
    jctrl_params_default(&c->jc, T_ft);
    const ur_model_t *arm = wpf_plan_model(plan);   /* the plan's robot line: limits and kinematics */
    jctrl_params_set_model(&c->jc, arm);

    gripper_params_t gp;
    gripper_params_default(&gp);
    for (int j = 0; j < UR5E_DOF; j++) {
        c->limits.q_min_rad[j] = arm->q_min_rad[j];
        c->limits.q_max_rad[j] = arm->q_max_rad[j];
        c->limits.qd_max_rad_s[j] = arm->qd_max_rad_s[j];
        c->limits.qdd_max_rad_s2[j] = arm->qdd_max_rad_s2[j];
        c->limits.qddd_max_rad_s3[j] = arm->qddd_max_rad_s3[j];
        c->limits.following_max_rad[j] = EXEC_FOLLOWING_BOUND_RAD;
    }
    c->limits.grip_width_max_m = gp.width_max_m;
    c->limits.grip_rot_max_rad = gp.rot_limit_rad;

    double vmax[UR5E_DOF], amax[UR5E_DOF], jmax[UR5E_DOF];
    const double F = speed_scale;
    exec_plan_limits(arm, F, vmax, amax, jmax);
    if (traj_plan_time(plan, vmax, amax, jmax, F, traj, err) != 0) return -1;
    c->rate = 1.0;
    c->rate_from = c->rate_to = 1.0;
    c->pause_ramp_s = pause_ramp_time(c);

    double q_prev[UR5E_DOF];
    memcpy(q_prev, plan->home_rad, sizeof q_prev);
    for (int i = 0; i < plan->num_segments; i++) {
        const wpf_segment_t *s = &plan->segments[i];
        if (s->kind == WPF_SEG_JOINT) {
            memcpy(q_prev, plan->waypoints_rad[s->first_waypoint + s->num_waypoints - 1], sizeof q_prev);
        } else if (s->kind == WPF_SEG_LINE) {
            double dq_ds[UR5E_DOF];
            if (validate_line(c, s, q_prev, dq_ds, err) != 0) return -1;
            double T0[16], T1[16];
            line_ref_t lr;
            jctrl_tcp_pose(&c->jc, q_prev, T0);
            wpf_line_target(s, T1);
            if (line_ref_init(&lr, T0, T1, s->speed_m_s) != 0 ||
                traj_line_pieces(traj, plan, i, lr.length_m, lr.angle_rad, dq_ds) != 0) {
                return wpf_error_set(err, s->line, 1, "cannot time this line segment (common/traj)");
            }
            memcpy(q_prev, s->q_target_rad, sizeof q_prev);
        }
    }
    obs_init(&c->obs, plan);
    return 0;
}
