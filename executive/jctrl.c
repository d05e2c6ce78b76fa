/* Damped-least-squares inverse-Jacobian controller and the line reference.
 * Rotation log/exp and the 6x6 solve are common/kin/so3.h. */
#include "jctrl.h"

#include <math.h>
#include <string.h>

#include "exec_limits.h"
#include "kin/so3.h"

void rot_log(const double T_a[16], const double T_b[16], double w[3])
{
    double Ra[9], Rb[9], R[9];
    kin_rot_of_pose(T_a, Ra);
    kin_rot_of_pose(T_b, Rb);
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++) {
            double s = 0;
            for (int k = 0; k < 3; k++) s += Ra[3 * k + r] * Rb[3 * k + c];   /* Ra^T Rb */
            R[3 * r + c] = s;
        }
    kin_rot_log(R, w);
}

void rot_error_world(const double T_ref[16], const double T_meas[16], double e[3])
{
    double Rr[9], Rm[9], R[9];
    kin_rot_of_pose(T_ref, Rr);
    kin_rot_of_pose(T_meas, Rm);
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++) {
            double s = 0;
            for (int k = 0; k < 3; k++) s += Rr[3 * r + k] * Rm[3 * c + k];   /* Rr Rm^T */
            R[3 * r + c] = s;
        }
    kin_rot_log(R, e);
}

/* ---- controller ----------------------------------------------------------- */

void jctrl_params_default(jctrl_params_t *p, const double T_flange_tcp[16])
{
    p->gain_pos_1_s = EXEC_JC_GAIN_POS_1_S;
    p->gain_rot_1_s = EXEC_JC_GAIN_ROT_1_S;
    p->sigma_damp = EXEC_JC_SIGMA_DAMP;
    p->lambda_max = EXEC_JC_LAMBDA_MAX;
    p->sigma_singular = EXEC_JC_SIGMA_SINGULAR;
    memcpy(p->T_flange_tcp, T_flange_tcp, sizeof p->T_flange_tcp);
    jctrl_params_set_model(p, &UR_MODEL_UR5E);
}

void jctrl_params_set_model(jctrl_params_t *p, const ur_model_t *model)
{
    p->model = model;
    for (int j = 0; j < UR5E_DOF; j++) {
        p->qd_max_rad_s[j] = EXEC_PLAN_LIMIT_FRACTION * model->qd_max_rad_s[j];
        p->qdd_max_rad_s2[j] = EXEC_PLAN_LIMIT_FRACTION * model->qdd_max_rad_s2[j];
    }
}

void jctrl_tcp_pose(const jctrl_params_t *p, const double q[UR5E_DOF], double T_base_tcp[16])
{
    double T_bf[16];
    ur_fk(p->model, q, T_bf);
    kin_mat_mul(T_bf, p->T_flange_tcp, T_base_tcp);
}

double jctrl_sigma_min(const jctrl_params_t *p, const double q[UR5E_DOF])
{
    double J[36];
    ur_jacobian(p->model, q, p->T_flange_tcp, J);
    return ur5e_sigma_min(J);
}

int jctrl_step(const jctrl_params_t *p, const double q_meas[UR5E_DOF], const double T_ref[16],
               const double twist_ref[6], const double qd_prev[UR5E_DOF], double dt, double qd_out[UR5E_DOF],
               jctrl_info_t *info)
{
    memset(info, 0, sizeof *info);
    for (int j = 0; j < UR5E_DOF; j++)
        if (!isfinite(q_meas[j]) || !isfinite(qd_prev[j])) return JCTRL_EINVAL;
    for (int i = 0; i < 6; i++)
        if (!isfinite(twist_ref[i])) return JCTRL_EINVAL;
    if (!(dt > 0.0)) return JCTRL_EINVAL;

    double T_meas[16], J[36];
    jctrl_tcp_pose(p, q_meas, T_meas);
    ur_jacobian(p->model, q_meas, p->T_flange_tcp, J);

    double e_pos[3] = {T_ref[3] - T_meas[3], T_ref[7] - T_meas[7], T_ref[11] - T_meas[11]};
    double e_rot[3];
    rot_error_world(T_ref, T_meas, e_rot);
    info->pos_err_m = sqrt(e_pos[0] * e_pos[0] + e_pos[1] * e_pos[1] + e_pos[2] * e_pos[2]);
    info->rot_err_rad = sqrt(e_rot[0] * e_rot[0] + e_rot[1] * e_rot[1] + e_rot[2] * e_rot[2]);
    info->sigma_min = ur5e_sigma_min(J);

    if (info->sigma_min < p->sigma_singular) {
        /* Report, never pass through: decelerate to rest (within the limits), no new motion. */
        for (int j = 0; j < UR5E_DOF; j++) {
            double step = p->qdd_max_rad_s2[j] * dt;
            double v = qd_prev[j];
            qd_out[j] = v > step ? v - step : (v < -step ? v + step : 0.0);
        }
        return JCTRL_SINGULAR;
    }

    /* Desired TCP twist: feed-forward plus error feedback. */
    double v[6];
    for (int i = 0; i < 3; i++) {
        v[i] = twist_ref[i] + p->gain_pos_1_s * e_pos[i];
        v[3 + i] = twist_ref[3 + i] + p->gain_rot_1_s * e_rot[i];
    }
    /* Damping grows smoothly as sigma_min falls below sigma_damp. */
    double lambda = 0.0;
    if (info->sigma_min < p->sigma_damp) {
        double r = info->sigma_min / p->sigma_damp;
        lambda = p->lambda_max * sqrt(1.0 - r * r);
    }
    info->lambda = lambda;
    double A[36];
    for (int r = 0; r < 6; r++)
        for (int c = 0; c < 6; c++) {
            double s = 0;
            for (int k = 0; k < 6; k++) s += J[6 * r + k] * J[6 * c + k];
            A[6 * r + c] = s + (r == c ? lambda * lambda + 1e-12 : 0.0);
        }
    double y[6];
    if (kin_solve6(A, v, y) != 0) return JCTRL_SINGULAR;
    double qd[UR5E_DOF];
    for (int j = 0; j < UR5E_DOF; j++) {
        double s = 0;
        for (int k = 0; k < 6; k++) s += J[6 * k + j] * y[k];
        qd[j] = s;
    }
    /* Velocity limit: scale the whole vector (keeps the direction). */
    double scale = 1.0;
    for (int j = 0; j < UR5E_DOF; j++) {
        double r = fabs(qd[j]) / p->qd_max_rad_s[j];
        if (r > 1.0 / scale) scale = 1.0 / r;
    }
    if (scale < 1.0) {
        info->limited = 1;
        for (int j = 0; j < UR5E_DOF; j++) qd[j] *= scale;
    }
    /* Acceleration limit: scale the change of velocity. */
    double ascale = 1.0;
    for (int j = 0; j < UR5E_DOF; j++) {
        double r = fabs(qd[j] - qd_prev[j]) / (p->qdd_max_rad_s2[j] * dt);
        if (r > 1.0 / ascale) ascale = 1.0 / r;
    }
    if (ascale < 1.0) info->limited = 1;
    for (int j = 0; j < UR5E_DOF; j++) {
        qd_out[j] = qd_prev[j] + ascale * (qd[j] - qd_prev[j]);
        if (!isfinite(qd_out[j])) return JCTRL_EINVAL;
    }
    return JCTRL_OK;
}

/* ---- line reference ------------------------------------------------------- */

int line_ref_init(line_ref_t *lr, const double T0[16], const double T1[16], double speed_m_s)
{
    for (int i = 0; i < 16; i++)
        if (!isfinite(T0[i]) || !isfinite(T1[i])) return -1;
    if (!isfinite(speed_m_s) || speed_m_s <= 0.0) return -1;
    memcpy(lr->T0, T0, sizeof lr->T0);
    memcpy(lr->T1, T1, sizeof lr->T1);
    for (int i = 0; i < 3; i++) lr->dp_m[i] = T1[4 * i + 3] - T0[4 * i + 3];
    rot_log(T0, T1, lr->w_body_rad);
    lr->length_m = sqrt(lr->dp_m[0] * lr->dp_m[0] + lr->dp_m[1] * lr->dp_m[1] + lr->dp_m[2] * lr->dp_m[2]);
    lr->angle_rad = sqrt(lr->w_body_rad[0] * lr->w_body_rad[0] + lr->w_body_rad[1] * lr->w_body_rad[1] +
                         lr->w_body_rad[2] * lr->w_body_rad[2]);
    double sv = INFINITY, sa = INFINITY;
    if (lr->length_m > 0.0) {
        sv = speed_m_s / lr->length_m;
        sa = EXEC_LINE_ACC_M_S2 / lr->length_m;
    }
    if (lr->angle_rad > 0.0) {
        if (EXEC_LINE_ROT_VEL_RAD_S / lr->angle_rad < sv) sv = EXEC_LINE_ROT_VEL_RAD_S / lr->angle_rad;
        if (EXEC_LINE_ROT_ACC_RAD_S2 / lr->angle_rad < sa) sa = EXEC_LINE_ROT_ACC_RAD_S2 / lr->angle_rad;
    }
    if (!isfinite(sv)) {   /* start == target */
        sv = 1.0;
        sa = 1.0;
    }
    lr->s_vel_max = sv;
    lr->s_acc_max = sa;
    return 0;
}

void line_ref_eval(const line_ref_t *lr, double s, double ds_dt, double T_ref[16], double twist_ref[6])
{
    if (s >= 1.0) {
        memcpy(T_ref, lr->T1, 16 * sizeof(double));
    } else {
        double w[3] = {s * lr->w_body_rad[0], s * lr->w_body_rad[1], s * lr->w_body_rad[2]};
        double dR[9], R0[9];
        kin_rot_exp(w, dR);
        kin_rot_of_pose(lr->T0, R0);
        for (int r = 0; r < 3; r++) {
            for (int c = 0; c < 3; c++) {
                double acc = 0;
                for (int k = 0; k < 3; k++) acc += R0[3 * r + k] * dR[3 * k + c];
                T_ref[4 * r + c] = acc;
            }
            T_ref[4 * r + 3] = lr->T0[4 * r + 3] + s * lr->dp_m[r];
        }
        T_ref[12] = T_ref[13] = T_ref[14] = 0.0;
        T_ref[15] = 1.0;
    }
    /* Angular velocity in the base frame: R0 w_body ds/dt (the geodesic's axis is fixed). */
    for (int r = 0; r < 3; r++) {
        twist_ref[r] = ds_dt * lr->dp_m[r];
        double acc = 0;
        for (int k = 0; k < 3; k++) acc += lr->T0[4 * r + k] * lr->w_body_rad[k];
        twist_ref[3 + r] = ds_dt * acc;
    }
}
