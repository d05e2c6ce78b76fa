/* The limit layer (see exec_core.h): the last step of every tick, the one
 * place every setpoint passes before it goes on the bus. */
#include <math.h>
#include <stdio.h>

#include "exec_core.h"
#include "exec_limits.h"

int exec_limit_layer(const exec_limits_t *lim, const exec_setpoint_t *prev, const exec_setpoint_t *sp,
                     const double *q_meas_rad, const double *q_cmd_meas_rad, double dt, char *why, int why_len)
{
    const double tol = 1.0 + EXEC_LIMIT_CHECK_REL_TOL;
    for (int j = 0; j < UR5E_DOF; j++) {
        if (!isfinite(sp->q_rad[j]) || !isfinite(sp->qd_rad_s[j])) {
            snprintf(why, (size_t)why_len, "joint %d setpoint not finite", j + 1);
            return EXEC_LIMIT_REFUSED;
        }
        if (sp->q_rad[j] < lim->q_min_rad[j] || sp->q_rad[j] > lim->q_max_rad[j]) {
            snprintf(why, (size_t)why_len, "joint %d setpoint %.6f rad outside [%.6f, %.6f]", j + 1, sp->q_rad[j],
                     lim->q_min_rad[j], lim->q_max_rad[j]);
            return EXEC_LIMIT_REFUSED;
        }
        double v = (sp->q_rad[j] - prev->q_rad[j]) / dt;
        if (fabs(v) > lim->qd_max_rad_s[j] * tol) {
            snprintf(why, (size_t)why_len, "joint %d velocity %.6f rad/s over the limit %.6f", j + 1, v,
                     lim->qd_max_rad_s[j]);
            return EXEC_LIMIT_REFUSED;
        }
        double a = (v - prev->qd_rad_s[j]) / dt;
        if (fabs(a) > lim->qdd_max_rad_s2[j] * tol) {
            snprintf(why, (size_t)why_len, "joint %d acceleration %.6f rad/s^2 over the limit %.6f", j + 1, a,
                     lim->qdd_max_rad_s2[j]);
            return EXEC_LIMIT_REFUSED;
        }
        double jk = (a - prev->qdd_rad_s2[j]) / dt;
        if (fabs(jk) > lim->qddd_max_rad_s3[j] * (1.0 + EXEC_LIMIT_JERK_REL_TOL)) {
            snprintf(why, (size_t)why_len, "joint %d jerk %.6f rad/s^3 over the limit %.6f", j + 1, jk,
                     lim->qddd_max_rad_s3[j]);
            return EXEC_LIMIT_REFUSED;
        }
    }
    if (!isfinite(sp->grip_width_m) || !isfinite(sp->grip_rotation_rad) || !isfinite(sp->grip_force_n) ||
        sp->grip_width_m < 0.0 || sp->grip_width_m > lim->grip_width_max_m ||
        fabs(sp->grip_rotation_rad) > lim->grip_rot_max_rad + 1e-12 || sp->grip_force_n < 0.0) {
        snprintf(why, (size_t)why_len, "gripper setpoint out of range (width %.6f m, rotation %.6f rad)",
                 sp->grip_width_m, sp->grip_rotation_rad);
        return EXEC_LIMIT_REFUSED;
    }
    /* Last: the arm is not following (blocked, or a servo that lost track):
     * the measurement vs the setpoint it answers (the one sent with its SYNC
     * counter; else the last that left), so that the bound depends neither on
     * the rate (the new setpoint is a tick of motion further) nor on how late
     * the feedback arrived (EXEC_SENT_HISTORY). A non-finite measurement
     * fails the check as well. */
    const double *q_cmd = q_cmd_meas_rad != NULL ? q_cmd_meas_rad : prev->q_rad;
    for (int j = 0; q_meas_rad != NULL && j < UR5E_DOF; j++) {
        double e = fabs(q_cmd[j] - q_meas_rad[j]);
        if (!(e <= lim->following_max_rad[j])) {
            snprintf(why, (size_t)why_len,
                     "joint %d following error %.6f rad over the bound %.6f (commanded %.6f, measured %.6f)", j + 1, e,
                     lim->following_max_rad[j], q_cmd[j], q_meas_rad[j]);
            return EXEC_LIMIT_FOLLOWING;
        }
    }
    return EXEC_LIMIT_OK;
}
