/* Tests of common/kin/so3: the rotation log near 0, near pi and at pi
 * (against rotations built here by the textbook Rodrigues formula, not by
 * kin_rot_exp), exp/log round trips, the continuity of the log across its
 * near-pi switch, and the 6x6 solve (residuals, singular and NaN input). */
#include "kin/so3.h"
#include "tap.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

#define PI 3.14159265358979323846

static uint64_t rng_state = 0x2545F4914F6CDD1Dull;
static double rnd(void) /* uniform [0, 1) */
{
    uint64_t x = rng_state;
    x ^= x << 13; x ^= x >> 7; x ^= x << 17;
    rng_state = x;
    return (double)(x >> 11) / 9007199254740992.0;
}

static void random_axis(double a[3])
{
    double n;
    do {
        int i;
        for (i = 0; i < 3; i++) a[i] = 2.0 * rnd() - 1.0;
        n = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    } while (n < 0.1 || n > 1.0);
    a[0] /= n; a[1] /= n; a[2] /= n;
}

/* R = cos I + sin [a]x + (1 - cos) a a^T, a a unit axis. */
static void rodrigues(const double a[3], double angle, double R[9])
{
    const double c = cos(angle), s = sin(angle), t = 1.0 - c;
    const double K[9] = {0, -a[2], a[1], a[2], 0, -a[0], -a[1], a[0], 0};
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) R[3 * i + j] = (i == j ? c : 0.0) + s * K[3 * i + j] + t * a[i] * a[j];
}

static double max_diff(const double *x, const double *y, int n)
{
    double m = 0.0;
    int i;
    for (i = 0; i < n; i++)
        if (fabs(x[i] - y[i]) > m) m = fabs(x[i] - y[i]);
    return m;
}

/* The antisymmetric-part-only log (the IK's form before so3.c): a control
 * that the angles below do reach the region where it fails. */
static void log_antisym_only(const double R[9], double w[3])
{
    const double vx = 0.5 * (R[7] - R[5]), vy = 0.5 * (R[2] - R[6]), vz = 0.5 * (R[3] - R[1]);
    const double s = sqrt(vx * vx + vy * vy + vz * vz);
    const double th = atan2(s, 0.5 * (R[0] + R[4] + R[8] - 1.0));
    const double k = (s > 1e-300) ? th / s : 1.0;
    w[0] = k * vx; w[1] = k * vy; w[2] = k * vz;
}

/* Checks kin_rot_log(R(axis, angle)): |w| = angle, exp(w) = R, and for
 * angle < pi the axis itself (at pi, -axis is as right). Returns the
 * reconstruction error. */
static double check_log(const double a[3], double angle, double tol_angle, double tol_axis)
{
    double R[9], w[3], Rw[9], n, wa[3];
    rodrigues(a, angle, R);
    kin_rot_log(R, w);
    n = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    CHECK(fabs(n - angle) <= tol_angle, "angle %.17g: |log| %.17g (error %.3g)", angle, n, fabs(n - angle));
    if (n > 0.0) {
        wa[0] = w[0] / n; wa[1] = w[1] / n; wa[2] = w[2] / n;
        rodrigues(wa, n, Rw);
    } else {
        memset(Rw, 0, sizeof Rw);
        Rw[0] = Rw[4] = Rw[8] = 1.0;
    }
    CHECK(max_diff(Rw, R, 9) <= 1e-12, "angle %.17g: exp(log R) differs from R by %.3g", angle, max_diff(Rw, R, 9));
    if (angle > 0.0 && angle < PI) {
        double d = 0.0, dn = 0.0;
        int i;
        for (i = 0; i < 3; i++) {
            d = fmax(d, fabs(wa[i] - a[i]));
            dn = fmax(dn, fabs(wa[i] + a[i]));
        }
        CHECK(d <= tol_axis, "angle %.17g: axis off by %.3g (sign flipped: %.3g)", angle, d, dn);
    }
    return max_diff(Rw, R, 9);
}

static void test_log_near_pi(void)
{
    /* Angles at and near pi, and on both sides of the branch switch. */
    const double angles[] = {PI, PI - 1e-15, PI - 1e-12, PI - 1e-9, PI - 1e-6, PI - 1e-4, PI - 1e-3, PI - 0.1,
                             PI - KIN_ROT_LOG_NEAR_PI_RAD - 1e-9, PI - KIN_ROT_LOG_NEAR_PI_RAD + 1e-9};
    const double coord[4][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.57735026918962573, -0.57735026918962573, 0.57735026918962573}};
    double worst_old = 0.0;
    int ia, k;
    tap_begin("so3: log near and at pi: angle, exp(log R) = R to 1e-12, axis and its sign");
    for (ia = 0; ia < (int)(sizeof angles / sizeof angles[0]); ia++) {
        for (k = 0; k < 4 + 40; k++) {
            double a[3], R[9], w_old[3], Rw[9], n;
            if (k < 4) memcpy(a, coord[k], sizeof a);
            else random_axis(a);
            /* Near pi the axis is conditioned like 1e-16 / (pi - angle) through
             * sin(angle), and like 1e-16 through the symmetric part. */
            check_log(a, angles[ia], 1e-14, 1e-9);
            rodrigues(a, angles[ia], R);
            log_antisym_only(R, w_old);
            n = sqrt(w_old[0] * w_old[0] + w_old[1] * w_old[1] + w_old[2] * w_old[2]);
            if (n > 0.0) {
                double wa[3] = {w_old[0] / n, w_old[1] / n, w_old[2] / n};
                rodrigues(wa, n, Rw);
            } else {
                memset(Rw, 0, sizeof Rw);
                Rw[0] = Rw[4] = Rw[8] = 1.0;
            }
            if (max_diff(Rw, R, 9) > worst_old) worst_old = max_diff(Rw, R, 9);
        }
    }
    printf("# antisymmetric-part-only log on the same rotations: worst exp(log R) error %.3g\n", worst_old);
    CHECK(worst_old > 1e-3, "control: the antisymmetric-only log should fail at pi (worst %.3g)", worst_old);
    tap_end();
}

static void test_log_small_and_mid(void)
{
    const double angles[] = {0.0, 1e-300, 1e-12, 1e-8, 1e-6, 1e-3, 0.5, 1.0, 2.0, 3.0};
    int ia, k;
    tap_begin("so3: log from 0 to 3 rad: angle to 1e-15 relative, axis to 1e-9, exp(log R) = R");
    for (ia = 0; ia < (int)(sizeof angles / sizeof angles[0]); ia++)
        for (k = 0; k < 40; k++) {
            double a[3];
            random_axis(a);
            check_log(a, angles[ia], 4e-16 * (angles[ia] > 1.0 ? angles[ia] : 1.0) + 2e-16 * angles[ia],
                      angles[ia] < 1e-12 ? 1.0 : 1e-9);
        }
    tap_end();
}

static void test_log_continuous_at_switch(void)
{
    int k;
    tap_begin("so3: log continuous across its near-pi switch (the two sides agree to 1e-13)");
    for (k = 0; k < 100; k++) {
        double a[3], R1[9], R2[9], w1[3], w2[3];
        random_axis(a);
        rodrigues(a, PI - KIN_ROT_LOG_NEAR_PI_RAD - 1e-10, R1);
        rodrigues(a, PI - KIN_ROT_LOG_NEAR_PI_RAD + 1e-10, R2);
        kin_rot_log(R1, w1);
        kin_rot_log(R2, w2);
        {   /* the two sides are 2e-10 rad apart along the axis */
            double d = 0.0;
            int i;
            for (i = 0; i < 3; i++) d = fmax(d, fabs(w2[i] - w1[i] - 2e-10 * a[i]));
            CHECK(d < 1e-13, "axis (%g %g %g): %.3g off", a[0], a[1], a[2], d);
        }
    }
    tap_end();
}

static void test_exp_log_round_trip(void)
{
    int k;
    tap_begin("so3: exp(log(exp(w))) = exp(w) and exp matches Rodrigues, angles in [0, pi]");
    for (k = 0; k < 500; k++) {
        double a[3], w[3], R[9], Rr[9], w2[3], R2[9];
        const double angle = PI * rnd();
        random_axis(a);
        w[0] = angle * a[0]; w[1] = angle * a[1]; w[2] = angle * a[2];
        kin_rot_exp(w, R);
        rodrigues(a, angle, Rr);
        CHECK(max_diff(R, Rr, 9) < 1e-14, "exp vs Rodrigues at %.6g rad: %.3g", angle, max_diff(R, Rr, 9));
        kin_rot_log(R, w2);
        kin_rot_exp(w2, R2);
        CHECK(max_diff(R, R2, 9) < 1e-13, "round trip at %.6g rad: %.3g", angle, max_diff(R, R2, 9));
    }
    tap_end();
}

static void test_solve6(void)
{
    int k, i, j;
    tap_begin("so3: kin_solve6: residual of random and SPD systems, singular and NaN refused");
    for (k = 0; k < 200; k++) {
        double A[36], b[6], x[6], r = 0.0, scale = 0.0;
        for (i = 0; i < 36; i++) A[i] = 2.0 * rnd() - 1.0;
        if (k % 2) { /* J^T J + 1e-6 I, as the IK and the controller build it */
            double J[36];
            memcpy(J, A, sizeof J);
            for (i = 0; i < 6; i++)
                for (j = 0; j < 6; j++) {
                    double s = 0.0;
                    int m;
                    for (m = 0; m < 6; m++) s += J[6 * m + i] * J[6 * m + j];
                    A[6 * i + j] = s + (i == j ? 1e-6 : 0.0);
                }
        }
        for (i = 0; i < 6; i++) b[i] = 2.0 * rnd() - 1.0;
        CHECK(kin_solve6(A, b, x) == 0, "system %d refused", k);
        for (i = 0; i < 6; i++) {
            double s = -b[i];
            for (j = 0; j < 6; j++) {
                s += A[6 * i + j] * x[j];
                scale = fmax(scale, fabs(A[6 * i + j] * x[j]));
            }
            r = fmax(r, fabs(s));
        }
        CHECK(r <= 1e-13 * (scale > 1.0 ? scale : 1.0), "system %d: residual %.3g (scale %.3g)", k, r, scale);
    }
    {
        double A[36] = {0}, b[6] = {1, 1, 1, 1, 1, 1}, x[6];
        for (i = 0; i < 5; i++) A[7 * i] = 1.0; /* rank 5 */
        CHECK(kin_solve6(A, b, x) == -1, "a rank-5 matrix was solved");
        A[35] = NAN;
        CHECK(kin_solve6(A, b, x) == -1, "a NaN pivot was solved");
    }
    tap_end();
}

int main(void)
{
    test_log_near_pi();
    test_log_small_and_mid();
    test_log_continuous_at_switch();
    test_exp_log_round_trip();
    test_solve6();
    return tap_done();
}
