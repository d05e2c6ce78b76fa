/* Reference math for the common/kin tests (test_kin.c, test_kin_gripper.c,
 * test_kin_shapes.c), independent of the library: a fixed-seed xorshift
 * (each test program starts from the same seed), angle wrapping, pose and
 * matrix helpers, and a numerical IK (Levenberg-Marquardt on FK alone). */
#ifndef TESTS_KIN_KIN_TEST_UTIL_H
#define TESTS_KIN_KIN_TEST_UTIL_H

#include "kin/ur5e_kin.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

#define PI 3.14159265358979323846

static uint64_t rng_state = 0x9E3779B97F4A7C15ull;
static inline double rnd(void) /* uniform [0, 1) */
{
    uint64_t x = rng_state;
    x ^= x >> 12; x ^= x << 25; x ^= x >> 27;
    rng_state = x;
    return (double)((x * 0x2545F4914F6CDD1Dull) >> 11) * (1.0 / 9007199254740992.0);
}
static inline double rnd_range(double lo, double hi) { return lo + (hi - lo) * rnd(); }

static inline void random_q(double q[6])
{
    int i;
    for (i = 0; i < 6; i++) q[i] = rnd_range(-PI, PI);
}

static inline double wrap(double a)
{
    a = fmod(a, 2 * PI);
    if (a > PI) a -= 2 * PI;
    if (a <= -PI) a += 2 * PI;
    return a;
}

/* max-norm distance modulo 2 pi */
static inline double qdist_mod(const double a[6], const double b[6])
{
    double m = 0;
    int i;
    for (i = 0; i < 6; i++) {
        double d = fabs(wrap(a[i] - b[i]));
        if (d > m) m = d;
    }
    return m;
}

/* Position error and an orientation error computed without the library:
 * angle = 2 asin(||R_A - R_B||_F / sqrt(8)) (exact for rotations). */
static inline void indep_pose_err(const double A[16], const double B[16], double *pe, double *re)
{
    double s = 0;
    int r, c;
    for (r = 0; r < 3; r++)
        for (c = 0; c < 3; c++) {
            double d = A[4 * r + c] - B[4 * r + c];
            s += d * d;
        }
    *pe = sqrt((A[3] - B[3]) * (A[3] - B[3]) + (A[7] - B[7]) * (A[7] - B[7]) + (A[11] - B[11]) * (A[11] - B[11]));
    s = sqrt(s / 8.0);
    *re = 2.0 * asin(s > 1 ? 1 : s);
}

static inline void mat3_mul(const double A[9], const double B[9], double C[9])
{
    int r, c, k;
    for (r = 0; r < 3; r++)
        for (c = 0; c < 3; c++) {
            double s = 0;
            for (k = 0; k < 3; k++) s += A[3 * r + k] * B[3 * k + c];
            C[3 * r + c] = s;
        }
}

static inline double max_abs_diff(const double *a, const double *b, int n)
{
    double m = 0;
    int i;
    for (i = 0; i < n; i++)
        if (fabs(a[i] - b[i]) > m) m = fabs(a[i] - b[i]);
    return m;
}

/* rotations about x, y, z as row-major 3x3 */
static inline void rot_x(double a, double R[9]) { double c = cos(a), s = sin(a); double M[9] = {1, 0, 0, 0, c, -s, 0, s, c}; memcpy(R, M, sizeof M); }
static inline void rot_y(double a, double R[9]) { double c = cos(a), s = sin(a); double M[9] = {c, 0, s, 0, 1, 0, -s, 0, c}; memcpy(R, M, sizeof M); }
static inline void rot_z(double a, double R[9]) { double c = cos(a), s = sin(a); double M[9] = {c, -s, 0, s, c, 0, 0, 0, 1}; memcpy(R, M, sizeof M); }

/* ---- brute-force numerical IK (independent: FK + finite-difference Jacobian) ---- */

/* Levenberg-Marquardt on the 12-vector (position, R - R_target) from FK alone. */
/* The model numeric_ik solves for (NULL: the UR5e through ur5e_fk). */
static const ur_model_t *numeric_ik_model = NULL;

static inline void residual12(const double q[6], const double T[16], double e[12])
{
    double F[16];
    int r, c;
    if (numeric_ik_model) ur_fk(numeric_ik_model, q, F);
    else ur5e_fk(q, F);
    for (r = 0; r < 3; r++) e[r] = F[4 * r + 3] - T[4 * r + 3];
    for (r = 0; r < 3; r++)
        for (c = 0; c < 3; c++) e[3 + 3 * r + c] = 0.5 * (F[4 * r + c] - T[4 * r + c]);
}

static inline int solve6(double A[6][7], double x[6])
{
    int c, r, k;
    for (c = 0; c < 6; c++) {
        int p = c;
        for (r = c + 1; r < 6; r++)
            if (fabs(A[r][c]) > fabs(A[p][c])) p = r;
        if (fabs(A[p][c]) < 1e-300) return -1;
        for (k = 0; k < 7; k++) { double t = A[c][k]; A[c][k] = A[p][k]; A[p][k] = t; }
        for (r = c + 1; r < 6; r++) {
            double f = A[r][c] / A[c][c];
            for (k = c; k < 7; k++) A[r][k] -= f * A[c][k];
        }
    }
    for (r = 5; r >= 0; r--) {
        double s = A[r][6];
        for (k = r + 1; k < 6; k++) s -= A[r][k] * x[k];
        x[r] = s / A[r][r];
    }
    return 0;
}

static inline double norm12(const double e[12])
{
    double s = 0;
    int i;
    for (i = 0; i < 12; i++) s += e[i] * e[i];
    return sqrt(s);
}

static inline int numeric_ik(const double T[16], double q[6])
{
    double lambda = 1e-3, e[12], en;
    int it, i, j, k;
    residual12(q, T, e);
    en = norm12(e);
    for (it = 0; it < 200 && en > 1e-13; it++) {
        double J[12][6], A[6][7], dq[6], qn[6], en2, e2[12];
        for (j = 0; j < 6; j++) {
            double qp[6], qm[6], ep[12], em[12];
            const double h = 1e-7;
            memcpy(qp, q, sizeof qp); memcpy(qm, q, sizeof qm);
            qp[j] += h; qm[j] -= h;
            residual12(qp, T, ep); residual12(qm, T, em);
            for (i = 0; i < 12; i++) J[i][j] = (ep[i] - em[i]) / (2 * h);
        }
        for (i = 0; i < 6; i++) {
            for (j = 0; j < 6; j++) {
                double s = 0;
                for (k = 0; k < 12; k++) s += J[k][i] * J[k][j];
                A[i][j] = s + (i == j ? lambda : 0);
            }
            {
                double s = 0;
                for (k = 0; k < 12; k++) s -= J[k][i] * e[k];
                A[i][6] = s;
            }
        }
        if (solve6(A, dq) != 0) return 0;
        for (i = 0; i < 6; i++) qn[i] = q[i] + dq[i];
        residual12(qn, T, e2);
        en2 = norm12(e2);
        if (en2 < en) {
            memcpy(q, qn, sizeof qn); memcpy(e, e2, sizeof e2); en = en2;
            lambda = fmax(lambda * 0.2, 1e-15);
        } else {
            lambda *= 10;
            if (lambda > 1e6) break;
        }
    }
    return en < 1e-10;
}

#endif
