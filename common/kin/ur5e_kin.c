/* UR kinematics for every model of ur_model.h, and the UR5e instance of
 * ur5e_kin.h. C99, no allocation, no global state.
 *
 * IK follows the classic closed form for the UR geometry (joints 2, 3, 4
 * parallel; a planar 2R arm between them): q1 from the wrist point P05,
 * q5 from the flange axis, q6 from the flange x/y axes, q2 + q3 + q4 from the
 * wrist orientation, q3 and q2 from the planar arm. Every candidate is checked
 * through FK, polished by a few damped Newton steps when needed, and
 * duplicates (coinciding branches at singularities) are dropped. */
#include "kin/ur5e_kin.h"
#include "kin/so3.h"

#include <math.h>
#include <string.h>

#define KIN_PI 3.14159265358979323846
#define KIN_TWO_PI (2.0 * KIN_PI)

/* IK tolerances. */
#define IK_DOMAIN_TOL 1e-9      /* |cos| may exceed 1 by this much from rounding before "unreachable" */
#define IK_WRIST_SING_TOL 1e-10 /* |sin q5| below this: wrist singular, q6 = q6_hint */
#define IK_BRANCH_SNAP 1e-12    /* cos within this of +-1: the two shoulder/elbow branches are one */
#define IK_ACCEPT_TOL 1e-6      /* candidate must reproduce the pose to this before polishing [m, rad] */
#define IK_POLISH_TOL 1e-12     /* polish only candidates worse than this [m, rad] */
#define IK_POLISH_ITERS 4       /* bounded number of damped Newton steps */
#define IK_SAME_SOL_TOL 1e-6    /* two solutions closer than this in max-norm [rad] are one */

/* ---- small matrix helpers ------------------------------------------------ */

void kin_mat_mul(const double A[16], const double B[16], double C[16])
{
    double R[16];
    int r, c, k;
    if (A[12] == 0.0 && A[13] == 0.0 && A[14] == 0.0 && A[15] == 1.0 && B[12] == 0.0 && B[13] == 0.0 &&
        B[14] == 0.0 && B[15] == 1.0) {
        /* Both rigid (every FK frame): the bottom row's products are known,
         * 36 multiplications instead of 64 (the planner's hottest call). */
        for (r = 0; r < 3; r++) {
            const double *a = A + 4 * r;
            for (c = 0; c < 3; c++) R[4 * r + c] = a[0] * B[c] + a[1] * B[4 + c] + a[2] * B[8 + c];
            R[4 * r + 3] = a[0] * B[3] + a[1] * B[7] + a[2] * B[11] + a[3];
        }
        R[12] = R[13] = R[14] = 0.0;
        R[15] = 1.0;
        memcpy(C, R, sizeof R);
        return;
    }
    for (r = 0; r < 4; r++)
        for (c = 0; c < 4; c++) {
            double s = 0.0;
            for (k = 0; k < 4; k++) s += A[4 * r + k] * B[4 * k + c];
            R[4 * r + c] = s;
        }
    memcpy(C, R, sizeof R); /* C may alias A or B */
}

void kin_mat_inv(const double T[16], double Tinv[16])
{
    double R[16];
    int r, c;
    for (r = 0; r < 3; r++)
        for (c = 0; c < 3; c++) R[4 * r + c] = T[4 * c + r];
    for (r = 0; r < 3; r++)
        R[4 * r + 3] = -(R[4 * r + 0] * T[3] + R[4 * r + 1] * T[7] + R[4 * r + 2] * T[11]);
    R[12] = R[13] = R[14] = 0.0;
    R[15] = 1.0;
    memcpy(Tinv, R, sizeof R);
}

static void set_identity(double T[16])
{
    memset(T, 0, 16 * sizeof T[0]);
    T[0] = T[5] = T[10] = T[15] = 1.0;
}

void kin_pose_from_quat(const double p[3], const double q_wxyz[4], double T[16])
{
    double w = q_wxyz[0], x = q_wxyz[1], y = q_wxyz[2], z = q_wxyz[3];
    double n = sqrt(w * w + x * x + y * y + z * z);
    if (!(n > 0.0)) { w = 1.0; x = y = z = 0.0; n = 1.0; }
    w /= n; x /= n; y /= n; z /= n;
    T[0] = 1.0 - 2.0 * (y * y + z * z);
    T[1] = 2.0 * (x * y - w * z);
    T[2] = 2.0 * (x * z + w * y);
    T[4] = 2.0 * (x * y + w * z);
    T[5] = 1.0 - 2.0 * (x * x + z * z);
    T[6] = 2.0 * (y * z - w * x);
    T[8] = 2.0 * (x * z - w * y);
    T[9] = 2.0 * (y * z + w * x);
    T[10] = 1.0 - 2.0 * (x * x + y * y);
    T[3] = p[0]; T[7] = p[1]; T[11] = p[2];
    T[12] = T[13] = T[14] = 0.0;
    T[15] = 1.0;
}

void kin_quat_from_pose(const double T[16], double q_wxyz[4])
{
    /* Shepperd: take the largest of w, x, y, z from the diagonal for accuracy. */
    double m00 = T[0], m11 = T[5], m22 = T[10];
    double tr = m00 + m11 + m22;
    double w, x, y, z, s, n;
    if (tr >= m00 && tr >= m11 && tr >= m22) {
        s = 2.0 * sqrt(1.0 + tr);
        w = 0.25 * s;
        x = (T[9] - T[6]) / s;
        y = (T[2] - T[8]) / s;
        z = (T[4] - T[1]) / s;
    } else if (m00 >= m11 && m00 >= m22) {
        s = 2.0 * sqrt(1.0 + m00 - m11 - m22);
        w = (T[9] - T[6]) / s;
        x = 0.25 * s;
        y = (T[1] + T[4]) / s;
        z = (T[2] + T[8]) / s;
    } else if (m11 >= m22) {
        s = 2.0 * sqrt(1.0 + m11 - m00 - m22);
        w = (T[2] - T[8]) / s;
        x = (T[1] + T[4]) / s;
        y = 0.25 * s;
        z = (T[6] + T[9]) / s;
    } else {
        s = 2.0 * sqrt(1.0 + m22 - m00 - m11);
        w = (T[4] - T[1]) / s;
        x = (T[2] + T[8]) / s;
        y = (T[6] + T[9]) / s;
        z = 0.25 * s;
    }
    if (w < 0.0) { w = -w; x = -x; y = -y; z = -z; }
    n = sqrt(w * w + x * x + y * y + z * z);
    q_wxyz[0] = w / n;
    q_wxyz[1] = x / n;
    q_wxyz[2] = y / n;
    q_wxyz[3] = z / n;
}

void kin_pose_from_rpy(const double xyz[3], const double rpy[3], double T[16])
{
    double cr = cos(rpy[0]), sr = sin(rpy[0]);
    double cp = cos(rpy[1]), sp = sin(rpy[1]);
    double cy = cos(rpy[2]), sy = sin(rpy[2]);
    /* R = Rz(yaw) Ry(pitch) Rx(roll) */
    T[0] = cy * cp;
    T[1] = cy * sp * sr - sy * cr;
    T[2] = cy * sp * cr + sy * sr;
    T[4] = sy * cp;
    T[5] = sy * sp * sr + cy * cr;
    T[6] = sy * sp * cr - cy * sr;
    T[8] = -sp;
    T[9] = cp * sr;
    T[10] = cp * cr;
    T[3] = xyz[0]; T[7] = xyz[1]; T[11] = xyz[2];
    T[12] = T[13] = T[14] = 0.0;
    T[15] = 1.0;
}

/* Rotation vector (axis * angle) of R_A^T R_B expressed in A's frame is not
 * needed here; the error angle uses atan2 so that it stays accurate near 0
 * (acos of the trace loses half the digits there). */
void kin_pose_error(const double A[16], const double B[16], double *pos_err_m, double *rot_err_rad)
{
    double dx = A[3] - B[3], dy = A[7] - B[7], dz = A[11] - B[11];
    double M[9];
    int r, c;
    /* M = R_A^T R_B */
    for (r = 0; r < 3; r++)
        for (c = 0; c < 3; c++)
            M[3 * r + c] = A[0 + r] * B[0 + c] + A[4 + r] * B[4 + c] + A[8 + r] * B[8 + c];
    {
        double vx = M[7] - M[5], vy = M[2] - M[6], vz = M[3] - M[1];
        double sin2 = sqrt(vx * vx + vy * vy + vz * vz); /* 2 sin(theta) */
        double cos2 = M[0] + M[4] + M[8] - 1.0;          /* 2 cos(theta) */
        if (pos_err_m) *pos_err_m = sqrt(dx * dx + dy * dy + dz * dz);
        if (rot_err_rad) *rot_err_rad = atan2(sin2, cos2);
    }
}

/* ---- forward kinematics ----------------------------------------------------- */

/* T_{i-1,i} = Rz(theta) Tz(d) Tx(a) Rx(alpha) */
static void dh_transform(double theta, double d, double a, double alpha, double T[16])
{
    double ct = cos(theta), st = sin(theta);
    double ca = cos(alpha), sa = sin(alpha);
    /* alpha is one of 0, +-pi/2: use exact values so that FK has no 6e-17 residues */
    if (alpha == 0.0) { ca = 1.0; sa = 0.0; }
    else if (alpha == KIN_PI / 2) { ca = 0.0; sa = 1.0; }
    else if (alpha == -KIN_PI / 2) { ca = 0.0; sa = -1.0; }
    T[0] = ct; T[1] = -st * ca; T[2] = st * sa;  T[3] = a * ct;
    T[4] = st; T[5] = ct * ca;  T[6] = -ct * sa; T[7] = a * st;
    T[8] = 0;  T[9] = sa;       T[10] = ca;      T[11] = d;
    T[12] = 0; T[13] = 0;       T[14] = 0;       T[15] = 1;
}

void ur_fk_frames(const ur_model_t *m, const double q[UR_DOF], double frames[UR_DOF + 1][16])
{
    int i;
    set_identity(frames[0]);
    for (i = 0; i < UR5E_DOF; i++) {
        double Ti[16];
        dh_transform(q[i], m->dh_d_m[i], m->dh_a_m[i], m->dh_alpha_rad[i], Ti);
        kin_mat_mul(frames[i], Ti, frames[i + 1]);
    }
}

void ur_fk(const ur_model_t *m, const double q[UR_DOF], double T_base_flange[16])
{
    double frames[UR5E_DOF + 1][16];
    ur_fk_frames(m, q, frames);
    memcpy(T_base_flange, frames[UR5E_DOF], 16 * sizeof(double));
}

void ur_jacobian(const ur_model_t *m, const double q[UR_DOF], const double tool_in_flange[16], double J[36])
{
    double frames[UR5E_DOF + 1][16];
    double p[3];
    int i;
    ur_fk_frames(m, q, frames);
    {
        const double *F = frames[UR5E_DOF];
        double t[3] = {0.0, 0.0, 0.0};
        if (tool_in_flange) { t[0] = tool_in_flange[3]; t[1] = tool_in_flange[7]; t[2] = tool_in_flange[11]; }
        p[0] = F[0] * t[0] + F[1] * t[1] + F[2] * t[2] + F[3];
        p[1] = F[4] * t[0] + F[5] * t[1] + F[6] * t[2] + F[7];
        p[2] = F[8] * t[0] + F[9] * t[1] + F[10] * t[2] + F[11];
    }
    for (i = 0; i < UR5E_DOF; i++) {
        const double *F = frames[i]; /* joint i+1 turns about z of frame i */
        double z[3] = {F[2], F[6], F[10]};
        double r[3] = {p[0] - F[3], p[1] - F[7], p[2] - F[11]};
        J[0 * 6 + i] = z[1] * r[2] - z[2] * r[1];
        J[1 * 6 + i] = z[2] * r[0] - z[0] * r[2];
        J[2 * 6 + i] = z[0] * r[1] - z[1] * r[0];
        J[3 * 6 + i] = z[0];
        J[4 * 6 + i] = z[1];
        J[5 * 6 + i] = z[2];
    }
}

int ur_within_limits(const ur_model_t *m, const double q[UR_DOF])
{
    int i;
    for (i = 0; i < UR5E_DOF; i++)
        if (!(q[i] >= m->q_min_rad[i] && q[i] <= m->q_max_rad[i])) return 0; /* NaN fails too */
    return 1;
}

/* ---- inverse kinematics ----------------------------------------------------- */

/* Angle wrapped into (-pi, pi]. */
static double wrap_pi(double a)
{
    a = fmod(a, KIN_TWO_PI);            /* (-2pi, 2pi) */
    if (a > KIN_PI) a -= KIN_TWO_PI;
    else if (a <= -KIN_PI) a += KIN_TWO_PI;
    return a;
}

/* Error twist e (position, rotation vector) taking the current pose C to the
 * target pose T, both in the base frame. */
static void pose_twist(const double C[16], const double T[16], double e[6])
{
    double M[9];
    int r, c;
    e[0] = T[3] - C[3]; e[1] = T[7] - C[7]; e[2] = T[11] - C[11];
    /* M = R_T R_C^T: rotation from current to target in the base frame */
    for (r = 0; r < 3; r++)
        for (c = 0; c < 3; c++)
            M[3 * r + c] = T[4 * r + 0] * C[4 * c + 0] + T[4 * r + 1] * C[4 * c + 1] + T[4 * r + 2] * C[4 * c + 2];
    kin_rot_log(M, e + 3);
}

/* Solves (J^T J + lambda I) dq = J^T e (6x6). */
static int damped_step(const double J[36], const double e[6], double lambda, double dq[6])
{
    double A[36], b[6];
    int r, c, k;
    for (r = 0; r < 6; r++) {
        for (c = 0; c < 6; c++) {
            double s = 0.0;
            for (k = 0; k < 6; k++) s += J[6 * k + r] * J[6 * k + c];
            A[6 * r + c] = s + (r == c ? lambda : 0.0);
        }
        {
            double s = 0.0;
            for (k = 0; k < 6; k++) s += J[6 * k + r] * e[k];
            b[r] = s;
        }
    }
    return kin_solve6(A, b, dq);
}

/* Pose error of q against T; max of position [m] and angle [rad]. */
static double ik_residual(const ur_model_t *m, const double q[UR5E_DOF], const double T[16])
{
    double F[16], p, r;
    ur_fk(m, q, F);
    kin_pose_error(F, T, &p, &r);
    return p > r ? p : r;
}

/* A few damped Newton steps; keeps the result only if it is better. */
static void ik_polish(const ur_model_t *m, double q[UR5E_DOF], const double T[16])
{
    double best = ik_residual(m, q, T);
    int it, i;
    for (it = 0; it < IK_POLISH_ITERS && best > IK_POLISH_TOL; it++) {
        double F[16], J[36], e[6], dq[6], qn[UR5E_DOF], res;
        ur_fk(m, q, F);
        pose_twist(F, T, e);
        ur_jacobian(m, q, NULL, J);
        if (damped_step(J, e, 1e-14, dq) != 0) return;
        for (i = 0; i < UR5E_DOF; i++) qn[i] = q[i] + dq[i];
        res = ik_residual(m, qn, T);
        if (!(res < best)) return;
        best = res;
        memcpy(q, qn, sizeof qn);
    }
}

/* Adds candidate q (wrapped, checked, polished) to sols unless a solution
 * within IK_SAME_SOL_TOL is there already. */
static void ik_add(const ur_model_t *m, double q[UR5E_DOF], const double T[16], double sols[UR5E_MAX_IK_SOLUTIONS][UR5E_DOF], int *n)
{
    int i, k;
    for (i = 0; i < UR5E_DOF; i++) {
        if (!isfinite(q[i])) return;
        q[i] = wrap_pi(q[i]);
    }
    if (!(ik_residual(m, q, T) < IK_ACCEPT_TOL)) return;
    ik_polish(m, q, T);
    for (i = 0; i < UR5E_DOF; i++) q[i] = wrap_pi(q[i]);
    for (k = 0; k < *n; k++) {
        double dmax = 0.0;
        for (i = 0; i < UR5E_DOF; i++) {
            double d = fabs(wrap_pi(q[i] - sols[k][i]));
            if (d > dmax) dmax = d;
        }
        if (dmax < IK_SAME_SOL_TOL) return;
    }
    if (*n < UR5E_MAX_IK_SOLUTIONS) {
        memcpy(sols[*n], q, UR5E_DOF * sizeof(double));
        (*n)++;
    }
}

/* q2 + q3 + q4 at the wrist singularity (s5 = 0, c5 = +-1) for a given q6:
 * x4 = c5 (c6 X - s6 Y), c234 = x4 . x1, s234 = x4 . (base z). */
static double wrist_singular_q234(const double X[3], const double Y[3], double c1, double s1, double c5, double q6)
{
    const double c6 = cos(q6), s6 = sin(q6);
    double x4[3];
    int i;
    for (i = 0; i < 3; i++) x4[i] = c5 * (c6 * X[i] - s6 * Y[i]);
    return atan2(x4[2], x4[0] * c1 + x4[1] * s1);
}

/* q6 at the wrist singularity: q6_hint when the planar arm can reach frame 4
 * with it; otherwise the q6 nearest to the hint with which it can (frame 4
 * then lies on the boundary of the reachable annulus: elbow stretched or
 * folded). q234 = q234(0) +- q6, and frame 4 sits on a circle of radius d5
 * around the planar wrist point, so the reachable q6 form an interval. */
static double wrist_singular_q6(const ur_model_t *m, const double X[3], const double Y[3], const double p05[3],
                                double c1, double s1, double c5, double q6_hint)
{
    const double d1 = m->dh_d_m[0], a2 = m->dh_a_m[1], a3 = m->dh_a_m[2], d5 = m->dh_d_m[4];
    const double lmax = fabs(a2) + fabs(a3), lmin = fabs(fabs(a2) - fabs(a3));
    /* planar wrist point (P05 in frame 1's x-y) */
    const double cu = p05[0] * c1 + p05[1] * s1, cv = p05[2] - d1;
    const double R = hypot(cu, cv), gam = atan2(cv, cu);
    const double th_h = wrist_singular_q234(X, Y, c1, s1, c5, q6_hint);
    const double slope = (wrap_pi(wrist_singular_q234(X, Y, c1, s1, c5, KIN_PI / 2) -
                                  wrist_singular_q234(X, Y, c1, s1, c5, 0.0)) > 0.0) ? 1.0 : -1.0;
    double lo, hi, sh, target, th_a, th_b, th;
    if (!(R > 1e-12)) return q6_hint; /* |P04| = d5 for every q6 */
    /* |P04|^2 = R^2 + d5^2 - 2 d5 R sin(q234 - gam) must lie in [lmin^2, lmax^2] */
    lo = (R * R + d5 * d5 - lmax * lmax) / (2.0 * d5 * R);
    hi = (R * R + d5 * d5 - lmin * lmin) / (2.0 * d5 * R);
    sh = sin(th_h - gam);
    if (sh >= lo && sh <= hi) return q6_hint;
    target = (sh < lo) ? lo : hi;
    if (target > 1.0) target = 1.0;
    if (target < -1.0) target = -1.0;
    th_a = gam + asin(target);
    th_b = gam + KIN_PI - asin(target);
    th = (fabs(wrap_pi(th_a - th_h)) <= fabs(wrap_pi(th_b - th_h))) ? th_a : th_b;
    return q6_hint + slope * wrap_pi(th - th_h);
}

int ur_ik(const ur_model_t *m, const double T[16], double q1_hint, double q6_hint,
          double sols[UR_MAX_IK_SOLUTIONS][UR_DOF])
{
    const double d1 = m->dh_d_m[0], a2 = m->dh_a_m[1], a3 = m->dh_a_m[2];
    const double d4 = m->dh_d_m[3], d5 = m->dh_d_m[4], d6 = m->dh_d_m[5];
    /* columns of the flange rotation and its position */
    const double X[3] = {T[0], T[4], T[8]};
    const double Y[3] = {T[1], T[5], T[9]};
    const double Z[3] = {T[2], T[6], T[10]};
    const double P[3] = {T[3], T[7], T[11]};
    double p05[3], r, q1c[2];
    int n = 0, nq1, i1, i5, i3, i;

    for (i = 0; i < 16; i++)
        if (!isfinite(T[i])) return 0;

    /* Wrist point P05 (frame 5 origin). Its component along the shoulder axis
     * z1 = (s1, -c1, 0) is d4, so its distance r from the base z axis is >= d4;
     * closer means unreachable (this also covers r = 0, where q1 is free). */
    for (i = 0; i < 3; i++) p05[i] = P[i] - d6 * Z[i];
    r = hypot(p05[0], p05[1]);
    if (r < d4 * (1.0 - IK_DOMAIN_TOL)) return 0;
    (void)q1_hint; /* see ur5e_kin.h: q1 is never undetermined for a UR (d4 > 0) */
    {
        double psi = atan2(p05[1], p05[0]);
        /* Near r = d4 the branch angle is ill-conditioned (phi ~ sqrt(r - d4));
         * snapping it to 0 costs a pose error of only about r - d4. */
        double ratio = d4 / r;
        double phi = (ratio > 1.0 - IK_BRANCH_SNAP) ? 0.0 : acos(ratio);
        q1c[0] = psi + phi + KIN_PI / 2;
        q1c[1] = psi - phi + KIN_PI / 2;
        nq1 = (phi == 0.0) ? 1 : 2; /* shoulder singular: branches coincide */
    }

    for (i1 = 0; i1 < nq1; i1++) {
        const double q1 = q1c[i1], c1 = cos(q1), s1 = sin(q1);
        /* Flange axes along the shoulder axis z1: z1.x6 = s5 c6, z1.y6 = -s5 s6,
         * z1.z6 = c5. Taking q5 = atan2(|s5|, c5) from all three keeps q5 accurate
         * near 0 and pi, where acos(c5) would lose half the digits. (With
         * P05.z1 = d4, the position form (P.z1 - d4) / d6 is the same c5.) */
        const double xz = X[0] * s1 - X[1] * c1;
        const double yz = Y[0] * s1 - Y[1] * c1;
        const double c5 = Z[0] * s1 - Z[1] * c1;
        const double s5abs = hypot(xz, yz);
        double q5c[2];
        int nq5;
        q5c[0] = atan2(s5abs, c5);
        q5c[1] = -q5c[0];
        nq5 = (s5abs < IK_WRIST_SING_TOL) ? 1 : 2; /* wrist singular: both signs are one solution */
        for (i5 = 0; i5 < nq5; i5++) {
            const double q5 = (nq5 == 1) ? (c5 > 0.0 ? 0.0 : KIN_PI) : q5c[i5];
            const double s5 = (nq5 == 1) ? 0.0 : (i5 == 0 ? s5abs : -s5abs);
            double q6, c6, s6, c234, s234, x4[3], u, v, c3, q3c[2];
            int nq3;
            if (nq5 == 1) {
                /* Wrist singular: axes 4 and 6 parallel; q6 is free, q2..q4 absorb it. */
                q6 = wrist_singular_q6(m, X, Y, p05, c1, s1, cos(q5), q6_hint);
            } else {
                q6 = (s5 > 0.0) ? atan2(-yz, xz) : atan2(yz, -xz);
            }
            c6 = cos(q6); s6 = sin(q6);
            /* x4 in the base frame = R06 (c5 c6, -c5 s6, -s5) */
            {
                const double cc = cos(q5);
                for (i = 0; i < 3; i++) x4[i] = cc * c6 * X[i] - cc * s6 * Y[i] - s5 * Z[i];
            }
            c234 = x4[0] * c1 + x4[1] * s1; /* x4 . x1 */
            s234 = x4[2];                   /* x4 . y1, y1 = base z */
            /* Frame 4 origin P04 = P05 - d5 z4 with z4 = (s234, -c234) in frame 1's
             * x-y plane: its planar coordinates (u, v) in frame 1 */
            u = p05[0] * c1 + p05[1] * s1 - d5 * s234;
            v = p05[2] - d1 + d5 * c234;
            c3 = (u * u + v * v - a2 * a2 - a3 * a3) / (2.0 * a2 * a3);
            if (fabs(c3) > 1.0 + IK_DOMAIN_TOL) continue;
            /* q3 ~ sqrt(1 - |c3|) is ill-conditioned at the stretched/folded
             * elbow; snapping costs a reach error of only ~|a2 a3| (1 - |c3|). */
            if (c3 > 1.0 - IK_BRANCH_SNAP) c3 = 1.0;
            if (c3 < -1.0 + IK_BRANCH_SNAP) c3 = -1.0;
            q3c[0] = acos(c3);
            q3c[1] = -q3c[0];
            nq3 = (q3c[0] == 0.0 || q3c[0] == KIN_PI) ? 1 : 2; /* elbow stretched/folded */
            for (i3 = 0; i3 < nq3; i3++) {
                const double q3 = q3c[i3];
                const double q2 = atan2(v, u) - atan2(a3 * sin(q3), a2 + a3 * cos(q3));
                const double q4 = atan2(s234, c234) - q2 - q3;
                double q[UR5E_DOF];
                q[0] = q1; q[1] = q2; q[2] = q3; q[3] = q4; q[4] = q5; q[5] = q6;
                ik_add(m, q, T, sols, &n);
            }
        }
    }
    return n;
}

int ur_ik_nearest(const ur_model_t *mdl, const double T[16], const double q_ref[UR_DOF], double q_out[UR_DOF])
{
    double sols[UR5E_MAX_IK_SOLUTIONS][UR5E_DOF];
    /* hints: keep the reference's wrist-3 angle at a wrist singularity */
    int n = ur_ik(mdl, T, q_ref[0], wrap_pi(q_ref[5]), sols);
    double best = HUGE_VAL;
    int k, i, found = 0;
    for (k = 0; k < n; k++) {
        double cand[UR5E_DOF], dmax = 0.0;
        int ok = 1;
        for (i = 0; i < UR5E_DOF && ok; i++) {
            /* the 2 pi equivalent of sols[k][i] nearest to q_ref[i] inside the limits */
            double bestj = HUGE_VAL, valj = 0.0;
            int m;
            for (m = -2; m <= 2; m++) {
                double c = sols[k][i] + m * KIN_TWO_PI;
                double d;
                if (c < mdl->q_min_rad[i] || c > mdl->q_max_rad[i]) continue;
                d = fabs(c - q_ref[i]);
                if (d < bestj) { bestj = d; valj = c; }
            }
            if (bestj == HUGE_VAL) ok = 0;
            cand[i] = valj;
            if (bestj > dmax) dmax = bestj;
        }
        if (ok && dmax < best) {
            best = dmax;
            memcpy(q_out, cand, sizeof cand);
            found = 1;
        }
    }
    return found ? 0 : -1;
}

/* Smallest eigenvalue of a symmetric 6x6 matrix by cyclic Jacobi sweeps. */
static double sym6_min_eig(const double S_in[36])
{
    double S[36];
    memcpy(S, S_in, sizeof S);
    for (int sweep = 0; sweep < 12; sweep++) {
        double off = 0.0;
        for (int p = 0; p < 6; p++)
            for (int q = p + 1; q < 6; q++) off += S[6 * p + q] * S[6 * p + q];
        if (off < 1e-30) break;
        for (int p = 0; p < 6; p++) {
            for (int q = p + 1; q < 6; q++) {
                double apq = S[6 * p + q];
                if (fabs(apq) < 1e-300) continue;
                double theta = (S[6 * q + q] - S[6 * p + p]) / (2.0 * apq);
                double t = (theta >= 0 ? 1.0 : -1.0) / (fabs(theta) + sqrt(theta * theta + 1.0));
                double c = 1.0 / sqrt(t * t + 1.0), s = t * c;
                for (int k = 0; k < 6; k++) {   /* S = G^T S G */
                    double skp = S[6 * k + p], skq = S[6 * k + q];
                    S[6 * k + p] = c * skp - s * skq;
                    S[6 * k + q] = s * skp + c * skq;
                }
                for (int k = 0; k < 6; k++) {
                    double spk = S[6 * p + k], sqk = S[6 * q + k];
                    S[6 * p + k] = c * spk - s * sqk;
                    S[6 * q + k] = s * spk + c * sqk;
                }
            }
        }
    }
    double m = S[0];
    for (int i = 1; i < 6; i++)
        if (S[7 * i] < m) m = S[7 * i];
    return m;
}

/* J^T J - s^2 I positive definite (Cholesky's pivots all > 0) exactly
 * when every eigenvalue of J^T J exceeds s^2: the threshold test without
 * the Jacobi sweeps. */
int ur5e_sigma_min_above(const double J[36], double s)
{
    double L[36];
    for (int r = 0; r < 6; r++)
        for (int c = 0; c <= r; c++) {
            double v = 0;
            for (int k = 0; k < 6; k++) v += J[6 * k + r] * J[6 * k + c];
            if (r == c) v -= s * s;
            L[6 * r + c] = v;
        }
    for (int j = 0; j < 6; j++) {
        double d = L[7 * j];
        for (int k = 0; k < j; k++) d -= L[6 * j + k] * L[6 * j + k];
        if (!(d > 0.0)) return 0;
        d = sqrt(d);
        L[7 * j] = d;
        for (int i = j + 1; i < 6; i++) {
            double v = L[6 * i + j];
            for (int k = 0; k < j; k++) v -= L[6 * i + k] * L[6 * j + k];
            L[6 * i + j] = v / d;
        }
    }
    return 1;
}

double ur5e_sigma_min(const double J[36])
{
    double JtJ[36];
    for (int r = 0; r < 6; r++)
        for (int c = 0; c < 6; c++) {
            double s = 0;
            for (int k = 0; k < 6; k++) s += J[6 * k + r] * J[6 * k + c];
            JtJ[6 * r + c] = s;
        }
    double l = sym6_min_eig(JtJ);
    return l > 0.0 ? sqrt(l) : 0.0;
}

/* ---- the UR5e instance (ur5e_kin.h) ------------------------------------------ */

void ur5e_fk_frames(const double q[UR5E_DOF], double frames[UR5E_DOF + 1][16]) { ur_fk_frames(&UR_MODEL_UR5E, q, frames); }
void ur5e_fk(const double q[UR5E_DOF], double T[16]) { ur_fk(&UR_MODEL_UR5E, q, T); }
void ur5e_jacobian(const double q[UR5E_DOF], const double tool_in_flange[16], double J[36])
{
    ur_jacobian(&UR_MODEL_UR5E, q, tool_in_flange, J);
}
int ur5e_within_limits(const double q[UR5E_DOF]) { return ur_within_limits(&UR_MODEL_UR5E, q); }
int ur5e_ik(const double T[16], double q1_hint, double q6_hint, double sols[UR5E_MAX_IK_SOLUTIONS][UR5E_DOF])
{
    return ur_ik(&UR_MODEL_UR5E, T, q1_hint, q6_hint, sols);
}
int ur5e_ik_nearest(const double T[16], const double q_ref[UR5E_DOF], double q_out[UR5E_DOF])
{
    return ur_ik_nearest(&UR_MODEL_UR5E, T, q_ref, q_out);
}
