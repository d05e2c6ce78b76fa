/* UR5e recursive Newton-Euler inverse dynamics (see ur5e_dyn.h). C99. */
#include "kin/ur5e_dyn.h"

#include <math.h>
#include <stddef.h>

static void cross3(const double a[3], const double b[3], double c[3])
{
    const double x = a[1] * b[2] - a[2] * b[1], y = a[2] * b[0] - a[0] * b[2], z = a[0] * b[1] - a[1] * b[0];
    c[0] = x;
    c[1] = y;
    c[2] = z;
}

static double dot3(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/* y = A x for a row-major 3x3 A. */
static void mat3_vec(const double A[9], const double x[3], double y[3])
{
    double r[3];
    for (int i = 0; i < 3; i++) r[i] = A[3 * i] * x[0] + A[3 * i + 1] * x[1] + A[3 * i + 2] * x[2];
    for (int i = 0; i < 3; i++) y[i] = r[i];
}

int ur_dyn_model_init(ur5e_dyn_model_t *m, const ur_model_t *arm)
{
    if (!arm) return -1;
    m->arm = arm;
    for (int i = 0; i < UR5E_DOF; i++)
        if (ur_link_inertial(arm, i + 1, &m->link[i]) != 0) return -1;
    return 0;
}

int ur5e_dyn_model_ur5e(ur5e_dyn_model_t *m) { return ur_dyn_model_init(m, &UR_MODEL_UR5E); }

int ur5e_dyn_add_to_flange(ur5e_dyn_model_t *m, double mass_kg, const double com_m[3], const double inertia_kg_m2[9])
{
    ur5e_inertial_t *L = &m->link[UR5E_DOF - 1];
    if (!(mass_kg >= 0.0) || !isfinite(mass_kg)) return -1;
    if (mass_kg == 0.0) return 0;
    const double M = L->mass_kg + mass_kg;
    double c[3], d1[3], d2[3];
    for (int a = 0; a < 3; a++) {
        c[a] = (L->mass_kg * L->com_m[a] + mass_kg * com_m[a]) / M;
        d1[a] = L->com_m[a] - c[a];
        d2[a] = com_m[a] - c[a];
    }
    /* parallel axis: I_c = I_1 + m1 (|d1|^2 E - d1 d1^T) + I_2 + m2 (...) */
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) {
            const double e = a == b ? 1.0 : 0.0;
            double v = L->inertia_kg_m2[3 * a + b] + L->mass_kg * (dot3(d1, d1) * e - d1[a] * d1[b]) +
                       mass_kg * (dot3(d2, d2) * e - d2[a] * d2[b]);
            if (inertia_kg_m2) v += inertia_kg_m2[3 * a + b];
            L->inertia_kg_m2[3 * a + b] = v;
        }
    L->mass_kg = M;
    for (int a = 0; a < 3; a++) L->com_m[a] = c[a];
    return 0;
}

int ur5e_dyn_add_gripper(ur5e_dyn_model_t *m, const gripper_params_t *gp)
{
    gripper_box_t boxes[GRIPPER_NUM_BOXES];
    double T_ft[16], T_fp[16];
    gripper_boxes(gp, gp->width_max_m, boxes);
    gripper_tcp_in_flange(gp, T_ft);
    kin_mat_mul(T_ft, boxes[0].T, T_fp);   /* palm box in the flange frame */
    const double mass = GRIPPER_PALM_MASS_KG + 2.0 * (GRIPPER_FINGER_MASS_KG + GRIPPER_PAD_MASS_KG);
    const double *s = boxes[0].size_m;
    const double D[3] = {mass * (s[1] * s[1] + s[2] * s[2]) / 12.0, mass * (s[0] * s[0] + s[2] * s[2]) / 12.0,
                         mass * (s[0] * s[0] + s[1] * s[1]) / 12.0};
    double I[9], com[3];
    for (int a = 0; a < 3; a++) {
        com[a] = T_fp[4 * a + 3];
        for (int b = 0; b < 3; b++) {
            double v = 0.0;
            for (int k = 0; k < 3; k++) v += T_fp[4 * a + k] * D[k] * T_fp[4 * b + k];
            I[3 * a + b] = v;
        }
    }
    return ur5e_dyn_add_to_flange(m, mass, com, I);
}

void ur5e_inverse_dynamics(const ur5e_dyn_model_t *m, const double q_rad[UR5E_DOF], const double qd_rad_s[UR5E_DOF],
                           const double qdd_rad_s2[UR5E_DOF], const double g_base_m_s2[3], double tau_n_m[UR5E_DOF])
{
    double fr[UR5E_DOF + 1][16];
    double w[UR5E_DOF + 1][3] = {{0}}, wd[UR5E_DOF + 1][3] = {{0}}, a[UR5E_DOF + 1][3];
    double F[UR5E_DOF][3], N[UR5E_DOF][3], c[UR5E_DOF][3];
    ur_fk_frames(m->arm, q_rad, fr);
    /* the base accelerates upwards at g: gravity on every link for free */
    for (int k = 0; k < 3; k++) a[0][k] = -g_base_m_s2[k];
    for (int i = 1; i <= UR5E_DOF; i++) {
        const double z[3] = {fr[i - 1][2], fr[i - 1][6], fr[i - 1][10]};
        const double qd = qd_rad_s ? qd_rad_s[i - 1] : 0.0, qdd = qdd_rad_s2 ? qdd_rad_s2[i - 1] : 0.0;
        double zq[3], t[3], r[3], rc[3], u[3];
        for (int k = 0; k < 3; k++) {
            zq[k] = z[k] * qd;
            w[i][k] = w[i - 1][k] + zq[k];
            r[k] = fr[i][4 * k + 3] - fr[i - 1][4 * k + 3];
        }
        cross3(w[i - 1], zq, t);
        for (int k = 0; k < 3; k++) wd[i][k] = wd[i - 1][k] + z[k] * qdd + t[k];
        cross3(wd[i], r, t);
        cross3(w[i], r, u);
        cross3(w[i], u, u);
        for (int k = 0; k < 3; k++) a[i][k] = a[i - 1][k] + t[k] + u[k];
        /* COM in the base frame, its acceleration, the link's wrench */
        const ur5e_inertial_t *L = &m->link[i - 1];
        const double R[9] = {fr[i][0], fr[i][1], fr[i][2], fr[i][4], fr[i][5], fr[i][6], fr[i][8], fr[i][9], fr[i][10]};
        mat3_vec(R, L->com_m, rc);
        for (int k = 0; k < 3; k++) c[i - 1][k] = fr[i][4 * k + 3] + rc[k];
        cross3(wd[i], rc, t);
        cross3(w[i], rc, u);
        cross3(w[i], u, u);
        for (int k = 0; k < 3; k++) F[i - 1][k] = L->mass_kg * (a[i][k] + t[k] + u[k]);
        /* N = Iw wd + w x (Iw w), Iw = R I R^T applied as R (I (R^T v)) */
        double v[3], Iv[3], Iw_w[3], Iw_wd[3];
        for (int k = 0; k < 3; k++) v[k] = R[k] * w[i][0] + R[3 + k] * w[i][1] + R[6 + k] * w[i][2];
        mat3_vec(L->inertia_kg_m2, v, Iv);
        mat3_vec(R, Iv, Iw_w);
        for (int k = 0; k < 3; k++) v[k] = R[k] * wd[i][0] + R[3 + k] * wd[i][1] + R[6 + k] * wd[i][2];
        mat3_vec(L->inertia_kg_m2, v, Iv);
        mat3_vec(R, Iv, Iw_wd);
        cross3(w[i], Iw_w, t);
        for (int k = 0; k < 3; k++) N[i - 1][k] = Iw_wd[k] + t[k];
    }
    /* backward: f, n of link i on link i-1 about the origin of frame i-1 */
    double f[3] = {0, 0, 0}, n[3] = {0, 0, 0};
    for (int i = UR5E_DOF; i >= 1; i--) {
        const double *p0 = &fr[i - 1][0];
        double r[3], rc[3], t[3], u[3];
        for (int k = 0; k < 3; k++) {
            r[k] = fr[i][4 * k + 3] - p0[4 * k + 3];
            rc[k] = c[i - 1][k] - p0[4 * k + 3];
        }
        cross3(r, f, t);    /* the outer links' force, moved from frame i to frame i-1 */
        cross3(rc, F[i - 1], u);
        for (int k = 0; k < 3; k++) {
            n[k] += t[k] + u[k] + N[i - 1][k];
            f[k] += F[i - 1][k];
        }
        const double z[3] = {fr[i - 1][2], fr[i - 1][6], fr[i - 1][10]};
        tau_n_m[i - 1] = dot3(n, z);
    }
}
