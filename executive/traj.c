/* Time parameterisation: trapezoidal path-parameter profiles (see traj.h). */
#include "traj.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

int sprofile_move(sprofile_t *p, double s0, double s1, double vmax, double amax)
{
    if (!isfinite(s0) || !isfinite(s1) || !isfinite(vmax) || !isfinite(amax) || vmax <= 0.0 || amax <= 0.0 ||
        s1 < s0)
        return -1;
    memset(p, 0, sizeof *p);
    p->s_start = s0;
    p->s_end = s1;
    p->acc = amax;
    double dist = s1 - s0;
    if (dist <= 0.0) return 0;   /* nothing to do: duration 0 */
    if (dist <= vmax * vmax / amax) {
        /* Triangular: never reaches vmax. */
        p->t_acc = sqrt(dist / amax);
        p->v_peak = amax * p->t_acc;
        p->t_cruise = 0.0;
    } else {
        p->t_acc = vmax / amax;
        p->v_peak = vmax;
        p->t_cruise = (dist - vmax * vmax / amax) / vmax;
    }
    p->t_dec = p->t_acc;
    p->duration = p->t_acc + p->t_cruise + p->t_dec;
    return 0;
}

int sprofile_stop(sprofile_t *p, double s0, double v0, double amax)
{
    if (!isfinite(s0) || !isfinite(v0) || !isfinite(amax) || amax <= 0.0 || v0 < 0.0) return -1;
    memset(p, 0, sizeof *p);
    p->s_start = s0;
    p->v_start = v0;
    p->v_peak = v0;
    p->acc = amax;
    p->t_dec = v0 / amax;
    p->duration = p->t_dec;
    p->s_end = s0 + 0.5 * v0 * p->t_dec;
    return 0;
}

void sprofile_eval(const sprofile_t *p, double t, double *s, double *ds_dt)
{
    if (t >= p->duration) {
        *s = p->s_end;
        *ds_dt = 0.0;
        return;
    }
    if (t < 0.0) t = 0.0;
    if (p->v_start > 0.0) {   /* stop profile: decelerate only */
        *s = p->s_start + p->v_start * t - 0.5 * p->acc * t * t;
        *ds_dt = p->v_start - p->acc * t;
    } else if (t < p->t_acc) {
        *s = p->s_start + 0.5 * p->acc * t * t;
        *ds_dt = p->acc * t;
    } else if (t < p->t_acc + p->t_cruise) {
        double tc = t - p->t_acc;
        *s = p->s_start + 0.5 * p->acc * p->t_acc * p->t_acc + p->v_peak * tc;
        *ds_dt = p->v_peak;
    } else {
        /* Deceleration, written from the end so that s reaches s_end exactly. */
        double tr = p->duration - t;
        *s = p->s_end - 0.5 * p->acc * tr * tr;
        *ds_dt = p->acc * tr;
    }
    if (*s > p->s_end) *s = p->s_end;
    if (*ds_dt < 0.0) *ds_dt = 0.0;
}

long sprofile_ticks(const sprofile_t *p, double dt)
{
    if (p->duration <= 0.0) return 0;
    return (long)ceil(p->duration / dt - 1e-9);
}

int traj_interval_from(traj_interval_t *iv, const double q_start[UR5E_DOF], const double q_end[UR5E_DOF],
                       const double vel_max_rad_s[UR5E_DOF], const double acc_max_rad_s2[UR5E_DOF])
{
    /* s_vel_max = min_j vmax_j / |dq_j|: the joint that needs longest sets the pace. */
    double sv = INFINITY, sa = INFINITY;
    for (int j = 0; j < UR5E_DOF; j++) {
        if (!isfinite(q_start[j]) || !isfinite(q_end[j])) return -1;
        iv->q_start[j] = q_start[j];
        iv->q_end[j] = q_end[j];
        double d = fabs(q_end[j] - q_start[j]);
        if (d > 0.0) {
            if (vel_max_rad_s[j] / d < sv) sv = vel_max_rad_s[j] / d;
            if (acc_max_rad_s2[j] / d < sa) sa = acc_max_rad_s2[j] / d;
        }
    }
    if (!isfinite(sv)) {   /* no motion at all */
        sv = 1.0;
        sa = 1.0;
        iv->s_vel_max = sv;
        iv->s_acc_max = sa;
        return sprofile_move(&iv->profile, 0.0, 0.0, sv, sa);
    }
    iv->s_vel_max = sv;
    iv->s_acc_max = sa;
    return sprofile_move(&iv->profile, 0.0, 1.0, sv, sa);
}

void traj_interval_eval(const traj_interval_t *iv, double s, double ds_dt, double q[UR5E_DOF],
                        double qd[UR5E_DOF])
{
    for (int j = 0; j < UR5E_DOF; j++) {
        double d = iv->q_end[j] - iv->q_start[j];
        q[j] = s >= 1.0 ? iv->q_end[j] : iv->q_start[j] + s * d;
        qd[j] = ds_dt * d;
    }
}

int traj_plan_build(const wpf_plan_t *plan, const double vel_max_rad_s[UR5E_DOF],
                    const double acc_max_rad_s2[UR5E_DOF], traj_plan_t *tp, wpf_error_t *err)
{
    double q_prev[UR5E_DOF];
    memcpy(q_prev, plan->home_rad, sizeof q_prev);
    memcpy(tp->vel_max_rad_s, vel_max_rad_s, sizeof tp->vel_max_rad_s);
    memcpy(tp->acc_max_rad_s2, acc_max_rad_s2, sizeof tp->acc_max_rad_s2);
    tp->num_intervals = 0;
    tp->total_duration_s = 0.0;
    for (int i = 0; i < plan->num_segments; i++) {
        const wpf_segment_t *s = &plan->segments[i];
        tp->first_interval[i] = -1;
        if (s->kind == WPF_SEG_LINE) {
            memcpy(q_prev, s->q_target_rad, sizeof q_prev);
            continue;
        }
        if (s->kind != WPF_SEG_JOINT) continue;
        tp->first_interval[i] = tp->num_intervals;
        for (int w = 0; w < s->num_waypoints; w++) {
            if (tp->num_intervals >= WPF_MAX_WAYPOINTS) {   /* cannot happen: one interval per waypoint */
                return wpf_error_set(err, s->line, 1, "too many joint intervals: WPF_MAX_WAYPOINTS = %d exceeded",
                                     WPF_MAX_WAYPOINTS);
            }
            traj_interval_t *iv = &tp->intervals[tp->num_intervals];
            const double *qw = plan->waypoints_rad[s->first_waypoint + w];
            if (traj_interval_from(iv, q_prev, qw, vel_max_rad_s, acc_max_rad_s2) != 0) {
                return wpf_error_set(err, s->line, 1, "cannot time-parameterise waypoint %d of this joint segment",
                                     w + 1);
            }
            tp->total_duration_s += iv->profile.duration;
            tp->num_intervals++;
            memcpy(q_prev, qw, sizeof q_prev);
        }
    }
    return 0;
}
