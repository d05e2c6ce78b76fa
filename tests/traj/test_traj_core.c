/* The trajectory core (common/traj) on seeded random joint polylines and
 * lines: sampled at 2 kHz, the finite differences computed here (not the
 * core's own derivatives) stay within the velocity, acceleration and jerk
 * limits; the path stays within the blend deviation bound of the polyline;
 * every stop and the end are reached exactly; the analytic derivatives agree
 * with the differences; a line keeps its zone speed inside its zones. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../tap.h"
#include "traj/traj_core.h"

#define NWP_MAX 12
static tc_piece_t g_pc[TC_JOINT_PIECES_MAX(NWP_MAX)];

static unsigned long long g_rng = 88172645463325252ULL;
static double urand(void)   /* xorshift64, seeded: deterministic */
{
    g_rng ^= g_rng << 13;
    g_rng ^= g_rng >> 7;
    g_rng ^= g_rng << 17;
    return (double)(g_rng >> 11) / 9007199254740992.0;
}

static void joint_limits(tc_limits_t *l)
{
    l->dim = 6;
    for (int j = 0; j < 6; j++) {
        l->vel[j] = 2.8;
        l->acc[j] = 7.2;
        l->jerk[j] = 90.0;
        l->dev[j] = 0.02;
    }
}

/* Distance (inf norm per joint, largest joint) from q to the polyline. */
static double dist_polyline(const double (*wp)[6], int n, const double *q)
{
    double best = INFINITY;
    for (int k = 0; k + 1 < n; k++) {
        double d[6], e[6], dd = 0.0, de = 0.0;
        for (int j = 0; j < 6; j++) {
            d[j] = wp[k + 1][j] - wp[k][j];
            e[j] = q[j] - wp[k][j];
            dd += d[j] * d[j];
            de += d[j] * e[j];
        }
        double s = dd > 0 ? de / dd : 0.0;
        if (s < 0) s = 0;
        if (s > 1) s = 1;
        /* The deviation bound is per joint about the same time; the
         * Euclidean closest point gives an upper bound of it. */
        double m = 0.0;
        for (int j = 0; j < 6; j++) {
            double r = fabs(e[j] - s * d[j]);
            if (r > m) m = r;
        }
        if (m < best) best = m;
    }
    return best;
}

typedef struct {
    double vmax, amax, jmax;   /* largest finite differences seen */
    double deriv_err;          /* largest |analytic - difference| velocity [rad/s] */
} diff_stats_t;

static void sample(const tc_piece_t *pc, int np, int dim, double dur, double dt, diff_stats_t *st,
                   const double (*wp)[6], int nwp, double *dev_max)
{
    double q[6], qd[6], qm1[6] = {0}, qm2[6] = {0}, qm3[6] = {0};
    int hint = 0;
    memset(st, 0, sizeof *st);
    *dev_max = 0.0;
    long n = (long)ceil(dur / dt) + 4;
    for (long i = 0; i <= n; i++) {
        double t = i * dt;
        tc_eval(pc, np, dim, t, &hint, q, qd, NULL, NULL);
        if (i == 0) {
            for (int j = 0; j < dim; j++) qm1[j] = qm2[j] = qm3[j] = q[j];
        }
        for (int j = 0; j < dim; j++) {
            double v = (q[j] - qm1[j]) / dt, v1 = (qm1[j] - qm2[j]) / dt, v2 = (qm2[j] - qm3[j]) / dt;
            double a = (v - v1) / dt, a1 = (v1 - v2) / dt, jk = (a - a1) / dt;
            if (fabs(v) > st->vmax) st->vmax = fabs(v);
            if (i >= 2 && fabs(a) > st->amax) st->amax = fabs(a);
            if (i >= 3 && fabs(jk) > st->jmax) st->jmax = fabs(jk);
            /* Mean velocity over the last tick vs the analytic one at its middle, loosely. */
            double vm;
            double qh[6];
            int h2 = hint;
            tc_eval(pc, np, dim, t - dt / 2, &h2, qh, qd, NULL, NULL);
            vm = qd[j];
            if (i >= 1 && fabs(vm - v) > st->deriv_err) st->deriv_err = fabs(vm - v);
        }
        if (wp) {
            double d = dist_polyline(wp, nwp, q);
            if (d > *dev_max) *dev_max = d;
        }
        memcpy(qm3, qm2, sizeof qm3);
        memcpy(qm2, qm1, sizeof qm2);
        memcpy(qm1, q, sizeof qm1);
    }
}

static void test_joint_random(void)
{
    tap_begin("traj core: 300 random joint polylines within v/a/j limits, blend deviation, stops exact");
    tc_limits_t lim;
    joint_limits(&lim);
    /* jerk: third differences amplify rounding of q (~1e-16 rad) by 1/dt^3 */
    const double dt = 1e-3, tol = 1.0 + 1e-6, tol_j = 1.0 + 1e-5;
    int blended = 0;
    for (int trial = 0; trial < 300; trial++) {
        double wp[NWP_MAX][6];
        unsigned char stop[NWP_MAX] = {0};
        int n = 2 + (int)(urand() * (NWP_MAX - 1));
        double scale = trial % 3 == 0 ? 0.02 : (trial % 3 == 1 ? 0.3 : 2.0);   /* tiny, medium, long segments */
        for (int j = 0; j < 6; j++) wp[0][j] = urand() * 2 - 1;
        for (int k = 1; k < n; k++) {
            for (int j = 0; j < 6; j++) wp[k][j] = wp[k - 1][j] + scale * (urand() * 2 - 1);
            stop[k] = urand() < 0.2;
        }
        if (trial % 7 == 0 && n > 2) memcpy(wp[1], wp[0], sizeof wp[0]);   /* a repeated waypoint */
        int np;
        double dur;
        int rc = tc_joint_build((const double(*)[6])wp, n, stop, &lim, g_pc, TC_JOINT_PIECES_MAX(NWP_MAX), &np, &dur);
        if (!CHECK(rc == TC_OK, "trial %d: build rc %d", trial, rc)) continue;
        diff_stats_t st;
        double dev;
        sample(g_pc, np, 6, dur, dt, &st, (const double(*)[6])wp, n, &dev);
        CHECK(st.vmax <= lim.vel[0] * tol, "trial %d: velocity %.6f over %.6f", trial, st.vmax, lim.vel[0]);
        CHECK(st.amax <= lim.acc[0] * tol, "trial %d: acceleration %.6f over %.6f", trial, st.amax, lim.acc[0]);
        CHECK(st.jmax <= lim.jerk[0] * tol_j, "trial %d: jerk %.4f over %.4f", trial, st.jmax, lim.jerk[0]);
        CHECK(dev <= lim.dev[0] * tol + 1e-12, "trial %d: deviation %.6f over %.6f", trial, dev, lim.dev[0]);
        CHECK(st.deriv_err < 2e-3, "trial %d: analytic velocity differs by %.3g", trial, st.deriv_err);
        /* The end, and every stop, exactly (the pieces are anchored on the waypoints). */
        double q[6];
        int h = 0;
        tc_eval(g_pc, np, 6, dur + 1.0, &h, q, NULL, NULL, NULL);
        for (int j = 0; j < 6; j++)
            CHECK(fabs(q[j] - wp[n - 1][j]) < 1e-12, "trial %d: end joint %d off by %.3g", trial, j, q[j] - wp[n - 1][j]);
        int stops_seen = 0;
        for (int i = 0; i < np; i++) {
            if (!g_pc[i].stop_end) continue;
            tc_eval(g_pc, np, 6, g_pc[i].t0_s + g_pc[i].dur_s, &h, q, NULL, NULL, NULL);
            double best = INFINITY;
            for (int k = 1; k < n; k++) {
                double m = 0;
                for (int j = 0; j < 6; j++) m = fmax(m, fabs(q[j] - wp[k][j]));
                best = fmin(best, m);
            }
            CHECK(best < 1e-12, "trial %d: stop %d not on a waypoint (%.3g)", trial, i, best);
            stops_seen++;
        }
        int forced = 0;
        for (int k = 1; k < n - 1; k++) forced += stop[k];
        CHECK(stops_seen >= 1, "trial %d: no stop at the end", trial);
        CHECK(stops_seen >= forced + 1 - (trial % 7 == 0), "trial %d: %d stops, %d forced", trial, stops_seen, forced);
        if (stops_seen == 1 && n > 3) blended++;
    }
    CHECK(blended > 10, "only %d polylines ran through without stopping", blended);
    tap_end();
}

static void test_blend_faster(void)
{
    tap_begin("traj core: blending through a waypoint is faster than stopping there");
    tc_limits_t lim;
    joint_limits(&lim);
    double wp[3][6] = {{0, 0, 0, 0, 0, 0}, {1, 0.5, 0, 0, 0, 0}, {2, 0.6, 0.2, 0, 0, 0}};
    unsigned char stop[3] = {0, 1, 0};
    int np;
    double d_blend, d_stop;
    CHECK(tc_joint_build((const double(*)[6])wp, 3, NULL, &lim, g_pc, 20, &np, &d_blend) == TC_OK, "build");
    CHECK(tc_joint_build((const double(*)[6])wp, 3, stop, &lim, g_pc, 20, &np, &d_stop) == TC_OK, "build stop");
    CHECK(d_blend < d_stop - 0.2, "blend %.3f s, stop %.3f s", d_blend, d_stop);
    /* Lower bound: the velocity limit alone. */
    CHECK(d_blend >= 2.0 / lim.vel[0], "blend %.3f s below the velocity bound %.3f s", d_blend, 2.0 / lim.vel[0]);
    tap_end();
}

static void test_line_zones(void)
{
    tap_begin("traj core: line profiles within limits, zone speed in the zones, s ends at 1");
    tc_limits_t lim = {.dim = 1};
    for (int trial = 0; trial < 200; trial++) {
        double L = 0.002 + urand() * 0.3;   /* [m] */
        lim.vel[0] = 0.25 / L;
        lim.acc[0] = 1.0 / L;
        lim.jerk[0] = 10.0 / L;
        lim.dev[0] = 0.0;
        double zs = trial % 4 == 1 || trial % 4 == 3 ? 0.004 / L : 0.0;
        double ze = trial % 4 >= 2 ? 0.004 / L : 0.0;
        double vz = 0.02 / L;
        int np;
        double dur;
        int rc = tc_line_build(zs, ze, vz, &lim, g_pc, TC_LINE_PIECES_MAX, &np, &dur);
        if (!CHECK(rc == TC_OK, "trial %d: rc %d", trial, rc)) continue;
        diff_stats_t st;
        double dev;
        sample(g_pc, np, 1, dur, 1e-3, &st, NULL, 0, &dev);
        const double tol = 1.0 + 1e-5;
        CHECK(st.vmax <= lim.vel[0] * tol, "trial %d: speed %.4f over %.4f", trial, st.vmax * L, lim.vel[0] * L);
        CHECK(st.amax <= lim.acc[0] * tol, "trial %d: acc %.4f over %.4f", trial, st.amax * L, lim.acc[0] * L);
        CHECK(st.jmax <= lim.jerk[0] * tol, "trial %d: jerk %.4f over %.4f", trial, st.jmax * L, lim.jerk[0] * L);
        double s, v;
        int h = 0;
        tc_eval(g_pc, np, 1, dur + 1, &h, &s, NULL, NULL, NULL);
        CHECK(fabs(s - 1.0) < 1e-9, "trial %d: s ends at %.12f", trial, s);
        /* Zone speed inside the zones. */
        for (double t = 0; t <= dur; t += 1e-3) {
            tc_eval(g_pc, np, 1, t, &h, &s, &v, NULL, NULL);
            int in_zone = (zs > 0 && s < zs) || (ze > 0 && s > 1 - ze);
            if (in_zone) CHECK(v <= vz * (1 + 1e-9), "trial %d: %.4f m/s in a zone at s %.4f", trial, v * L, s);
        }
        /* Not trivially slow: at most the time at zone speed over the zones, plus the transit, plus 1 s. */
        double bound = (zs + ze) / vz + 1.0 / lim.vel[0] + 1.0;
        CHECK(dur < bound, "trial %d: %.3f s, expected under %.3f", trial, dur, bound);
    }
    tap_end();
}

static void test_bad_input(void)
{
    tap_begin("traj core: bad limits and non-finite waypoints are refused");
    tc_limits_t lim;
    joint_limits(&lim);
    double wp[2][6] = {{0}, {1, 0, 0, 0, 0, NAN}};
    int np;
    double d;
    CHECK(tc_joint_build((const double(*)[6])wp, 2, NULL, &lim, g_pc, 20, &np, &d) == TC_EINVAL, "NaN waypoint");
    wp[1][5] = 0;
    lim.jerk[2] = 0;
    CHECK(tc_joint_build((const double(*)[6])wp, 2, NULL, &lim, g_pc, 20, &np, &d) == TC_EINVAL, "zero jerk");
    joint_limits(&lim);
    CHECK(tc_joint_build((const double(*)[6])wp, 2, NULL, &lim, g_pc, 2, &np, &d) == TC_ECAP, "capacity");
    tap_end();
}

int main(void)
{
    test_joint_random();
    test_blend_faster();
    test_line_zones();
    test_bad_input();
    return tap_done();
}
