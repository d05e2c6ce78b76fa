/* Tests of common/kin's kinematics: UR5e FK, Jacobian, IK, singularities,
 * limits and pose helpers. Expected values come from hand derivations (noted
 * at each case), finite differences, an independent numerical IK and
 * brute-force enumeration. Deterministic (fixed-seed xorshift). Diagnostic
 * numbers go to stdout as "# ..." lines. The gripper geometry and the UR5e
 * collision shapes are tested in test_kin_gripper.c and test_kin_shapes.c. */
#include "kin/ur5e_kin.h"
#include "kin_test_util.h"
#include "tap.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* ---- FK against hand-computed poses ---------------------------------------------- */

static void check_pose(const char *what, const double q[6], const double p[3], const double R[9])
{
    double T[16], e = 0;
    int r, c;
    ur5e_fk(q, T);
    for (r = 0; r < 3; r++) {
        e = fmax(e, fabs(T[4 * r + 3] - p[r]));
        for (c = 0; c < 3; c++) e = fmax(e, fabs(T[4 * r + c] - R[3 * r + c]));
    }
    CHECK(e < 1e-12, "%s: FK differs from the hand-computed pose by %g", what, e);
    CHECK(T[12] == 0 && T[13] == 0 && T[14] == 0 && T[15] == 1, "%s: bottom row", what);
}

static void test_fk_hand(void)
{
    const double d1 = 0.1625, a2 = -0.425, a3 = -0.3922, d4 = 0.1333, d5 = 0.0997, d6 = 0.0996;
    tap_begin("fk_hand_computed_poses");
    {
        /* q = 0: T = Tz(d1) Rx(pi/2) Tx(a2 + a3) Tz(d4) Rx(pi/2) Tz(d5) Rx(-pi/2) Tz(d6):
         * p = (a2 + a3, -d4 - d6, d1 - d5), R = Rx(pi/2). */
        const double q[6] = {0, 0, 0, 0, 0, 0};
        const double p[3] = {a2 + a3, -d4 - d6, d1 - d5};
        const double R[9] = {1, 0, 0, 0, 0, -1, 0, 1, 0};
        check_pose("zero", q, p, R);
    }
    {
        /* q1 = pi/2 only: the zero pose turned by Rz(pi/2): (x, y) -> (-y, x), R = Rz Rx. */
        const double q[6] = {PI / 2, 0, 0, 0, 0, 0};
        const double p[3] = {d4 + d6, a2 + a3, d1 - d5};
        const double R[9] = {0, 0, 1, 1, 0, 0, 0, 1, 0};
        check_pose("q1=pi/2", q, p, R);
    }
    {
        /* home [0, -pi/2, pi/2, -pi/2, -pi/2, 0]: upper arm up, forearm along -x,
         * tool down: p = (a3 - d5, -d4, d1 - a2 - d6); x6 = +y, y6 = +x, z6 = -z. */
        const double q[6] = {0, -PI / 2, PI / 2, -PI / 2, -PI / 2, 0};
        const double p[3] = {a3 - d5, -d4, d1 - a2 - d6};
        const double R[9] = {0, 1, 0, 1, 0, 0, 0, 0, -1};
        check_pose("home", q, p, R);
    }
    {
        /* q5 = pi/2 only: frame 5 at (a2 + a3, -d4, d1 - d5), z5 = -x:
         * p = (a2 + a3 - d6, -d4, d1 - d5); x6 = -y, y6 = +z, z6 = -x. */
        const double q[6] = {0, 0, 0, 0, PI / 2, 0};
        const double p[3] = {a2 + a3 - d6, -d4, d1 - d5};
        const double R[9] = {0, 0, -1, -1, 0, 0, 0, 1, 0};
        check_pose("q5=pi/2", q, p, R);
    }
    {
        /* q3 = pi/2 only: forearm straight down from the elbow at (a2, 0, d1):
         * p = (a2 + d5, -d4 - d6, d1 + a3); x6 = +z, y6 = -x, z6 = -y. */
        const double q[6] = {0, 0, PI / 2, 0, 0, 0};
        const double p[3] = {a2 + d5, -d4 - d6, d1 + a3};
        const double R[9] = {0, -1, 0, 0, 0, -1, 1, 0, 0};
        check_pose("q3=pi/2", q, p, R);
    }
    {
        /* q6 turns the flange about its own z: T(q6) = T(0) Rz(q6). */
        double q[6] = {0.3, -1.1, 0.8, -0.4, 1.2, 0.0}, T0[16], T1[16], Rz[16] = {0};
        const double a = 0.7;
        int r, c;
        ur5e_fk(q, T0);
        q[5] = a;
        ur5e_fk(q, T1);
        Rz[0] = cos(a); Rz[1] = -sin(a); Rz[4] = sin(a); Rz[5] = cos(a); Rz[10] = 1; Rz[15] = 1;
        {
            double e = fmax(fabs(T1[3] - T0[3]), fmax(fabs(T1[7] - T0[7]), fabs(T1[11] - T0[11])));
            for (r = 0; r < 3; r++)
                for (c = 0; c < 3; c++) {
                    double s = 0;
                    int k;
                    for (k = 0; k < 3; k++) s += T0[4 * r + k] * Rz[4 * k + c];
                    e = fmax(e, fabs(T1[4 * r + c] - s));
                }
            CHECK(e < 1e-12, "q6 rotation about flange z: %g", e);
        }
    }
    {
        /* frames: frames[6] equals ur5e_fk, frame 1 origin at (0, 0, d1), frame 2 at
         * distance |a2| from frame 1 for any q. */
        double q[6], F[7][16], T[16];
        int k;
        for (k = 0; k < 100; k++) {
            random_q(q);
            ur5e_fk_frames(q, F);
            ur5e_fk(q, T);
            CHECK(max_abs_diff(F[6], T, 16) == 0.0, "frames[6] != fk");
            CHECK(fabs(F[1][3]) < 1e-15 && fabs(F[1][7]) < 1e-15 && fabs(F[1][11] - d1) < 1e-15, "frame 1 origin");
            CHECK(fabs(hypot(hypot(F[2][3] - F[1][3], F[2][7] - F[1][7]), F[2][11] - F[1][11]) - fabs(a2)) < 1e-12,
                  "frame 2 distance");
            CHECK(max_abs_diff(F[0], (const double[16]){1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}, 16) == 0,
                  "frame 0 identity");
        }
    }
    tap_end();
}

/* ---- Jacobian vs finite differences ----------------------------------------- */

static void test_jacobian(void)
{
    int k, i, r;
    double worst = 0;
    tap_begin("jacobian_vs_central_differences");
    for (k = 0; k < 300; k++) {
        double q[6], J[36], tool[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
        const double h = 1e-6;
        const int with_tool = k % 2;
        random_q(q);
        tool[3] = rnd_range(-0.05, 0.05); tool[7] = rnd_range(-0.05, 0.05); tool[11] = rnd_range(0.0, 0.2);
        ur5e_jacobian(q, with_tool ? tool : NULL, J);
        for (i = 0; i < 6; i++) {
            double qp[6], qm[6], Tp[16], Tm[16], col[6], Pp[3], Pm[3], D[9], Rm[9], Rp[9];
            memcpy(qp, q, sizeof qp); memcpy(qm, q, sizeof qm);
            qp[i] += h; qm[i] -= h;
            ur5e_fk(qp, Tp); ur5e_fk(qm, Tm);
            for (r = 0; r < 3; r++) {
                double tx = with_tool ? tool[3] : 0, ty = with_tool ? tool[7] : 0, tz = with_tool ? tool[11] : 0;
                Pp[r] = Tp[4 * r] * tx + Tp[4 * r + 1] * ty + Tp[4 * r + 2] * tz + Tp[4 * r + 3];
                Pm[r] = Tm[4 * r] * tx + Tm[4 * r + 1] * ty + Tm[4 * r + 2] * tz + Tm[4 * r + 3];
                col[r] = (Pp[r] - Pm[r]) / (2 * h);
            }
            /* omega: skew part of (R(q+h) - R(q-h)) R(q)^T / 2h ~ dR/dq R^T */
            {
                double T0[16], Rt[9], Dm[9];
                int a, b;
                ur5e_fk(q, T0);
                for (a = 0; a < 3; a++)
                    for (b = 0; b < 3; b++) {
                        Rp[3 * a + b] = Tp[4 * a + b];
                        Rm[3 * a + b] = Tm[4 * a + b];
                        Rt[3 * a + b] = T0[4 * b + a];
                        Dm[3 * a + b] = (Rp[3 * a + b] - Rm[3 * a + b]) / (2 * h);
                    }
                mat3_mul(Dm, Rt, D);
                col[3] = 0.5 * (D[7] - D[5]);
                col[4] = 0.5 * (D[2] - D[6]);
                col[5] = 0.5 * (D[3] - D[1]);
            }
            for (r = 0; r < 6; r++) {
                double e = fabs(J[6 * r + i] - col[r]);
                if (e > worst) worst = e;
                CHECK(e < 1e-7, "q#%d J[%d][%d] = %.12g, finite difference %.12g", k, r, i, J[6 * r + i], col[r]);
            }
        }
    }
    printf("# jacobian: max |J - finite difference| over 300 configurations = %.3g\n", worst);
    tap_end();
}

/* ---- IK round trip ---------------------------------------------------------------- */

static void test_ik_round_trip(void)
{
    const int N = 10000;
    int k, s, nsol_hist[9] = {0}, missing = 0;
    double worst_p = 0, worst_r = 0, worst_r_lib = 0, worst_orig = 0;
    tap_begin("ik_fk_round_trip_10000_random_poses");
    for (k = 0; k < N; k++) {
        double q[6], T[16], sols[8][6], best = 1e9;
        int n;
        random_q(q);
        ur5e_fk(q, T);
        n = ur5e_ik(T, 0.0, 0.0, sols);
        CHECK(n >= 1 && n <= 8, "pose %d: %d solutions", k, n);
        if (n < 0 || n > 8) continue;
        nsol_hist[n]++;
        for (s = 0; s < n; s++) {
            double F[16], pe, re, pe2, re2;
            int j;
            for (j = 0; j < 6; j++)
                CHECK(sols[s][j] > -PI && sols[s][j] <= PI && isfinite(sols[s][j]),
                      "pose %d sol %d joint %d = %g outside (-pi, pi]", k, s, j, sols[s][j]);
            ur5e_fk(sols[s], F);
            indep_pose_err(F, T, &pe, &re);
            kin_pose_error(F, T, &pe2, &re2);
            if (pe > worst_p) worst_p = pe;
            if (re > worst_r) worst_r = re;
            if (re2 > worst_r_lib) worst_r_lib = re2;
            CHECK(pe < 1e-9, "pose %d sol %d: position error %g m", k, s, pe);
            CHECK(re < 1e-9, "pose %d sol %d: orientation error %g rad", k, s, re);
            if (qdist_mod(sols[s], q) < best) best = qdist_mod(sols[s], q);
            {
                int t;
                for (t = 0; t < s; t++)
                    CHECK(qdist_mod(sols[s], sols[t]) > 1e-6, "pose %d: solutions %d and %d coincide", k, t, s);
            }
        }
        if (best > worst_orig) worst_orig = best;
        if (!(best < 1e-6)) missing++;
    }
    CHECK(missing == 0, "%d of %d poses: the generating q is not among the solutions", missing, N);
    printf("# ik round trip over %d random q: max position error %.3g m, max orientation error %.3g rad "
           "(library measure %.3g rad), max distance of generating q to nearest solution %.3g rad\n",
           N, worst_p, worst_r, worst_r_lib, worst_orig);
    printf("# solution counts:");
    for (s = 0; s <= 8; s++) printf(" %d:%d", s, nsol_hist[s]);
    printf("\n");
    tap_end();
}

static void test_ik_brute_force(void)
{
    const int POSES = 50, STARTS = 48;
    int k, st, converged = 0, unmatched = 0, found_hist_total = 0, analytic_total = 0;
    tap_begin("ik_none_missed_against_numerical_multistart");
    for (k = 0; k < POSES; k++) {
        double q[6], T[16], sols[8][6];
        int n, hit[8] = {0}, s;
        random_q(q);
        ur5e_fk(q, T);
        n = ur5e_ik(T, 0, 0, sols);
        analytic_total += n;
        for (st = 0; st < STARTS; st++) {
            double qs[6], best = 1e9;
            int bi = -1;
            random_q(qs);
            if (!numeric_ik(T, qs)) continue;
            converged++;
            for (s = 0; s < n; s++) {
                double d = qdist_mod(qs, sols[s]);
                if (d < best) { best = d; bi = s; }
            }
            if (best < 1e-6) hit[bi] = 1;
            else {
                unmatched++;
                CHECK(0, "pose %d: numerical solution %.9f %.9f %.9f %.9f %.9f %.9f matches no analytic one (%g)",
                      k, qs[0], qs[1], qs[2], qs[3], qs[4], qs[5], best);
            }
        }
        for (s = 0; s < n; s++) found_hist_total += hit[s];
    }
    CHECK(converged > POSES * STARTS / 4, "numerical IK converged only %d times", converged);
    printf("# brute force: %d poses x %d starts, %d converged, %d unmatched, "
           "%d of %d analytic solutions reached numerically\n",
           POSES, STARTS, converged, unmatched, found_hist_total, analytic_total);
    tap_end();
}

/* ---- singularities --------------------------------------------------------------- */

static int all_finite(double (*sols)[6], int n)
{
    int s, j;
    for (s = 0; s < n; s++)
        for (j = 0; j < 6; j++)
            if (!isfinite(sols[s][j])) return 0;
    return 1;
}

static double worst_fk_err(double (*sols)[6], int n, const double T[16])
{
    double w = 0, F[16], pe, re;
    int s;
    for (s = 0; s < n; s++) {
        ur5e_fk(sols[s], F);
        indep_pose_err(F, T, &pe, &re);
        w = fmax(w, fmax(pe, re));
    }
    return w;
}

static void test_singular_wrist(void)
{
    int k, nadjusted = 0;
    tap_begin("ik_wrist_singularity_q6_hint");
    for (k = 0; k < 200; k++) {
        double q[6], T[16], sols[8][6], sols2[8][6], best = 1e9;
        const double hint = rnd_range(-3.0, 3.0);
        int n, n2, s, nsing = 0, nadj_before = nadjusted;
        random_q(q);
        q[4] = (k % 2) ? 0.0 : PI; /* sin q5 = 0 */
        if (k % 10 == 0) q[2] = 0.05 * (rnd() - 0.5); /* nearly stretched: some hints unreachable */
        ur5e_fk(q, T);
        /* any hint: q6 = hint on the singular solutions, FK reproduces T */
        n = ur5e_ik(T, 0.0, hint, sols);
        CHECK(n >= 1 && all_finite(sols, n), "wrist: %d solutions, finite %d", n, all_finite(sols, n));
        CHECK(worst_fk_err(sols, n, T) < 1e-9, "wrist: FK error %g", worst_fk_err(sols, n, T));
        for (s = 0; s < n; s++) {
            if (fabs(sin(sols[s][4])) < 1e-9) {
                nsing++;
                /* q6 = hint, unless the arm cannot reach the pose with it: then the
                 * elbow must be on its stretched/folded boundary */
                if (sols[s][5] != wrap(hint)) {
                    nadjusted++;
                    CHECK(fabs(sin(sols[s][2])) < 1e-5, "wrist: q6 = %.17g differs from hint %.17g with q3 = %g",
                          sols[s][5], hint, sols[s][2]);
                }
                CHECK(sols[s][4] == 0.0 || sols[s][4] == PI, "wrist: q5 = %g not exactly 0 or pi", sols[s][4]);
            }
        }
        /* the singular shoulder branch has q5 = 0 or pi for both signs of q5,
         * which are one solution: at most the two elbow branches remain */
        CHECK(nsing >= 1 && nsing <= 2, "wrist: %d solutions with sin q5 = 0 (q5 signs must merge)", nsing);
        /* hint = the generating q6: the generating q itself must come back */
        n2 = ur5e_ik(T, 0.0, q[5], sols2);
        /* an adjusted q6 puts the elbow on its boundary, where its two branches are one */
        CHECK(n2 == n + (nadjusted > nadj_before ? 1 : 0), "wrist: solution counts %d (hint) vs %d (own q6)", n, n2);
        for (s = 0; s < n2; s++) best = fmin(best, qdist_mod(sols2[s], q));
        CHECK(best < 1e-9, "wrist: generating q not found with its own q6 as hint (%g)", best);
    }
    printf("# wrist: %d singular solutions needed a q6 other than the hint (hint unreachable)\n", nadjusted);
    tap_end();
}

/* A configuration at the shoulder singularity: the planar wrist point
 * x1-coordinate a2 c2 + a3 c23 + d5 s234 = 0 (P05 at distance d4 from base z). */
static void shoulder_singular_q(double q[6])
{
    const double a2 = -0.425, a3 = -0.3922, d5 = 0.0997;
    double c2, c23, x;
    do {
        q[1] = rnd_range(-PI, PI);
        c2 = cos(q[1]);
        c23 = (rnd_range(-0.5, 0.5) * d5 - a2 * c2) / a3;
    } while (fabs(c23) > 0.999);
    q[2] = wrap(((rnd() < 0.5) ? acos(c23) : -acos(c23)) - q[1]);
    x = a2 * c2 + a3 * cos(q[1] + q[2]);
    {
        double s234 = -x / d5, q234 = (rnd() < 0.5) ? asin(s234) : PI - asin(s234);
        q[3] = wrap(q234 - q[1] - q[2]);
    }
    q[0] = rnd_range(-PI, PI);
    q[4] = rnd_range(0.3, 2.8) * (rnd() < 0.5 ? 1 : -1);
    q[5] = rnd_range(-PI, PI);
}

static void test_singular_shoulder(void)
{
    int k;
    double worst_r = 0;
    tap_begin("ik_shoulder_singularity_branches_merge");
    for (k = 0; k < 200; k++) {
        double q[6], T[16], sols[8][6], sols_b[8][6], p05[3], best = 1e9;
        int n, nb, s, i;
        shoulder_singular_q(q);
        ur5e_fk(q, T);
        for (i = 0; i < 3; i++) p05[i] = T[4 * i + 3] - 0.0996 * T[4 * i + 2];
        worst_r = fmax(worst_r, fabs(hypot(p05[0], p05[1]) - 0.1333));
        n = ur5e_ik(T, 0.0, 0.0, sols);
        nb = ur5e_ik(T, 2.5, 0.0, sols_b);
        CHECK(n >= 1 && n <= 4, "shoulder: %d solutions (the two q1 branches must merge into one)", n);
        CHECK(all_finite(sols, n), "shoulder: non-finite");
        CHECK(worst_fk_err(sols, n, T) < 1e-9, "shoulder: FK error %g", worst_fk_err(sols, n, T));
        for (s = 0; s < n; s++) {
            best = fmin(best, qdist_mod(sols[s], q));
            CHECK(fabs(wrap(sols[s][0] - q[0])) < 1e-6, "shoulder: q1 %g differs from the only branch %g", sols[s][0], q[0]);
        }
        CHECK(best < 1e-6, "shoulder: generating q not found (%g)", best);
        CHECK(nb == n && (n == 0 || max_abs_diff(&sols[0][0], &sols_b[0][0], 6 * n) == 0.0),
              "shoulder: q1_hint changed the result (documented: no effect)");
    }
    {
        /* P05 on the base z axis: unreachable with d4 > 0; defined result 0. */
        const double T[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0.4, 0, 0, 0, 1};
        double sols[8][6];
        CHECK(ur5e_ik(T, 0.3, 0.0, sols) == 0, "P05 on base axis must be unreachable");
    }
    printf("# shoulder: constructed poses have |r - d4| <= %.3g m\n", worst_r);
    tap_end();
}

static void test_singular_elbow(void)
{
    int k;
    tap_begin("ik_elbow_singularity_reported_once");
    for (k = 0; k < 200; k++) {
        double q[6], T[16], sols[8][6], best = 1e9;
        int n, s, t;
        random_q(q);
        q[2] = (k % 2) ? 0.0 : PI; /* stretched / folded */
        ur5e_fk(q, T);
        n = ur5e_ik(T, 0.0, 0.0, sols);
        CHECK(n >= 1 && all_finite(sols, n), "elbow: %d solutions", n);
        CHECK(worst_fk_err(sols, n, T) < 1e-9, "elbow: FK error %g", worst_fk_err(sols, n, T));
        for (s = 0; s < n; s++) {
            best = fmin(best, qdist_mod(sols[s], q));
            /* no two solutions with the same q1 and q5 that both have q3 = q[2] */
            for (t = 0; t < s; t++)
                CHECK(!(fabs(wrap(sols[s][0] - sols[t][0])) < 1e-6 && fabs(wrap(sols[s][4] - sols[t][4])) < 1e-6 &&
                        fabs(wrap(sols[s][2] - q[2])) < 1e-6 && fabs(wrap(sols[t][2] - q[2])) < 1e-6),
                      "elbow: the coinciding branch is reported twice");
        }
        CHECK(best < 1e-6, "elbow: generating q not found (%g)", best);
        /* only the generating (q1, q5) branch is stretched; its two elbow branches merge */
        CHECK(n <= 7, "elbow: %d solutions, expected the stretched branch merged", n);
    }
    tap_end();
}

/* Near (not at) the singularities: q5, q3 tiny or near pi, and poses just off
 * the shoulder singularity. Every solution must still reproduce the pose and
 * the generating q must be within the merge tolerance of one solution. */
static void test_near_singular(void)
{
    static const double eps[] = {1e-13, 1e-11, 1e-9, 1e-8, 1e-7, 1e-6, 1e-5, 1e-3};
    const int NE = (int)(sizeof eps / sizeof eps[0]);
    int k, e, which;
    double worst = 0, worst_orig = 0;
    tap_begin("ik_near_singular_accuracy");
    for (which = 0; which < 3; which++)
        for (e = 0; e < NE; e++)
            for (k = 0; k < 40; k++) {
                double q[6], T[16], sols[8][6], best = 1e9, err;
                int n, s;
                const double sg = (k % 2) ? 1.0 : -1.0;
                if (which == 2) {
                    shoulder_singular_q(q);
                    q[1] += sg * eps[e]; /* moves the planar wrist point off the base axis */
                } else {
                    random_q(q);
                    q[which == 0 ? 4 : 2] = ((k % 4) < 2 ? 0.0 : PI) + sg * eps[e];
                    q[which == 0 ? 4 : 2] = wrap(q[which == 0 ? 4 : 2]);
                }
                ur5e_fk(q, T);
                n = ur5e_ik(T, 0.0, q[5], sols);
                err = worst_fk_err(sols, n, T);
                worst = fmax(worst, err);
                CHECK(n >= 1 && all_finite(sols, n), "near-singular %d eps %g: %d solutions", which, eps[e], n);
                CHECK(err < 1e-9, "near-singular %d eps %g: FK error %g", which, eps[e], err);
                for (s = 0; s < n; s++) best = fmin(best, qdist_mod(sols[s], q));
                worst_orig = fmax(worst_orig, best);
                /* within the branch snap (cos within 1e-12 of +-1, i.e. angles up to
                 * ~1.4e-6 rad) the merged solution is an exact solution of a pose
                 * 1e-12 away, whose other joints may differ by more (ill-conditioned
                 * there): the header allows 1e-4 rad */
                CHECK(best < 1e-4, "near-singular %d eps %g: generating q %g away", which, eps[e], best);
            }
    printf("# near-singular: max FK error %.3g, max distance of generating q %.3g rad\n", worst, worst_orig);
    tap_end();
}

/* ---- limits and ik_nearest --------------------------------------------------- */

static void test_limits(void)
{
    int i, k;
    tap_begin("joint_limits_and_ik_nearest");
    CHECK(fabs(UR5E_JOINT_VEL_LIMIT_RAD_S - PI) < 1e-15, "velocity limit %g", UR5E_JOINT_VEL_LIMIT_RAD_S);
    for (i = 0; i < 6; i++) {
        const double lim = (i == 2) ? PI : 2 * PI;
        double q[6] = {0, 0, 0, 0, 0, 0};
        CHECK(fabs(UR5E_JOINT_MAX_RAD[i] - lim) < 1e-15 && fabs(UR5E_JOINT_MIN_RAD[i] + lim) < 1e-15, "limit %d", i);
        q[i] = lim;             CHECK(ur5e_within_limits(q), "joint %d at +limit rejected", i);
        q[i] = -lim;            CHECK(ur5e_within_limits(q), "joint %d at -limit rejected", i);
        q[i] = lim + 1e-9;      CHECK(!ur5e_within_limits(q), "joint %d beyond +limit accepted", i);
        q[i] = -lim - 1e-9;     CHECK(!ur5e_within_limits(q), "joint %d beyond -limit accepted", i);
        q[i] = NAN;             CHECK(!ur5e_within_limits(q), "joint %d NaN accepted", i);
    }
    /* ik_nearest against a brute-force enumeration of all 2 pi shifts */
    for (k = 0; k < 300; k++) {
        double q[6], qref[6], T[16], sols[8][6], out[6], bf_best = 1e9;
        int n, s, j, rc;
        random_q(q);
        ur5e_fk(q, T);
        for (j = 0; j < 6; j++) qref[j] = (j == 2) ? rnd_range(-PI, PI) : rnd_range(-2 * PI, 2 * PI);
        if (k % 3 == 0) /* an exact solution, shifted by 2 pi on some joints */
            for (j = 0; j < 6; j++) qref[j] = q[j] + ((j != 2 && rnd() < 0.5) ? (q[j] > 0 ? -2 * PI : 2 * PI) : 0);
        n = ur5e_ik(T, 0, wrap(qref[5]), sols);
        rc = ur5e_ik_nearest(T, qref, out);
        CHECK(rc == 0, "ik_nearest failed on a reachable pose");
        if (rc != 0) continue;
        CHECK(ur5e_within_limits(out), "ik_nearest outside limits");
        CHECK(worst_fk_err((double (*)[6])out, 1, T) < 1e-9, "ik_nearest result does not reach T");
        for (s = 0; s < n; s++) {
            int m[6];
            for (m[0] = -2; m[0] <= 2; m[0]++)
            for (m[1] = -2; m[1] <= 2; m[1]++)
            for (m[2] = -2; m[2] <= 2; m[2]++)
            for (m[3] = -2; m[3] <= 2; m[3]++)
            for (m[4] = -2; m[4] <= 2; m[4]++)
            for (m[5] = -2; m[5] <= 2; m[5]++) {
                double c[6], d = 0;
                for (j = 0; j < 6; j++) c[j] = sols[s][j] + 2 * PI * m[j];
                if (!ur5e_within_limits(c)) continue;
                for (j = 0; j < 6; j++) d = fmax(d, fabs(c[j] - qref[j]));
                bf_best = fmin(bf_best, d);
            }
        }
        {
            double d = 0;
            for (j = 0; j < 6; j++) d = fmax(d, fabs(out[j] - qref[j]));
            CHECK(fabs(d - bf_best) < 1e-12, "ik_nearest distance %g, brute force %g", d, bf_best);
            if (k % 3 == 0) CHECK(d < 1e-9, "ik_nearest missed the exact reference (%g)", d);
        }
    }
    {
        const double T[16] = {1, 0, 0, 2.0, 0, 1, 0, 0, 0, 0, 1, 0.5, 0, 0, 0, 1}; /* 2 m away */
        const double qref[6] = {0, 0, 0, 0, 0, 0};
        double out[6], sols[8][6];
        CHECK(ur5e_ik(T, 0, 0, sols) == 0, "out-of-reach pose has solutions");
        CHECK(ur5e_ik_nearest(T, qref, out) == -1, "ik_nearest on an unreachable pose must return -1");
    }
    {
        double T[16] = {1, 0, 0, 0.3, 0, 1, 0, 0.1, 0, 0, 1, 0.3, 0, 0, 0, 1}, sols[8][6];
        T[5] = NAN;
        CHECK(ur5e_ik(T, 0, 0, sols) == 0, "NaN pose has solutions");
    }
    tap_end();
}

/* ---- pose helpers -------------------------------------------------------------- */

static void test_pose_helpers(void)
{
    int k, r, c;
    tap_begin("pose_helpers_rpy_quat_inverse_error");
    for (k = 0; k < 2000; k++) {
        double xyz[3] = {rnd_range(-1, 1), rnd_range(-1, 1), rnd_range(-1, 1)};
        double rpy[3] = {rnd_range(-PI, PI), rnd_range(-PI / 2, PI / 2), rnd_range(-PI, PI)};
        double T[16], Rx[9], Ry[9], Rz[9], Rzy[9], R[9], qt[4], T2[16], Ti[16], I[16], e = 0;
        kin_pose_from_rpy(xyz, rpy, T);
        rot_x(rpy[0], Rx); rot_y(rpy[1], Ry); rot_z(rpy[2], Rz);
        mat3_mul(Rz, Ry, Rzy); mat3_mul(Rzy, Rx, R);
        for (r = 0; r < 3; r++) {
            e = fmax(e, fabs(T[4 * r + 3] - xyz[r]));
            for (c = 0; c < 3; c++) e = fmax(e, fabs(T[4 * r + c] - R[3 * r + c]));
        }
        CHECK(e < 1e-14, "rpy: differs from Rz Ry Rx by %g", e);
        kin_quat_from_pose(T, qt);
        CHECK(qt[0] >= 0, "quat: qw %g < 0", qt[0]);
        CHECK(fabs(qt[0] * qt[0] + qt[1] * qt[1] + qt[2] * qt[2] + qt[3] * qt[3] - 1) < 1e-14, "quat: not unit");
        kin_pose_from_quat(xyz, qt, T2);
        CHECK(max_abs_diff(T, T2, 16) < 1e-14, "quat round trip differs by %g", max_abs_diff(T, T2, 16));
        kin_mat_inv(T, Ti);
        kin_mat_mul(T, Ti, I);
        {
            double Id[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
            CHECK(max_abs_diff(I, Id, 16) < 1e-14, "T * inv(T) != I (%g)", max_abs_diff(I, Id, 16));
            kin_mat_mul(Ti, T, I);
            CHECK(max_abs_diff(I, Id, 16) < 1e-14, "inv(T) * T != I");
        }
        {
            /* quaternion -> matrix -> quaternion returns the input up to sign */
            double q4[4] = {rnd_range(-1, 1), rnd_range(-1, 1), rnd_range(-1, 1), rnd_range(-1, 1)}, n, back[4], sgn;
            n = sqrt(q4[0] * q4[0] + q4[1] * q4[1] + q4[2] * q4[2] + q4[3] * q4[3]);
            for (r = 0; r < 4; r++) q4[r] /= n;
            kin_pose_from_quat(xyz, q4, T2);
            kin_quat_from_pose(T2, back);
            sgn = (q4[0] < 0) ? -1 : 1;
            for (r = 0; r < 4; r++) CHECK(fabs(back[r] - sgn * q4[r]) < 1e-14, "quat -> R -> quat component %d", r);
        }
        {
            /* pose error of a known rotation angle about a random axis */
            double ax[3] = {rnd_range(-1, 1), rnd_range(-1, 1), rnd_range(-1, 1)}, an, ang, qq[4], B[16], R2[16], pe, re;
            an = sqrt(ax[0] * ax[0] + ax[1] * ax[1] + ax[2] * ax[2]);
            ang = (k % 4 == 0) ? 1e-11 * (1 + k) : ((k % 4 == 1) ? PI - 1e-7 : rnd_range(0, PI));
            qq[0] = cos(ang / 2);
            for (r = 0; r < 3; r++) qq[1 + r] = sin(ang / 2) * ax[r] / an;
            {
                double z3[3] = {0.01, -0.02, 0.03};
                kin_pose_from_quat(z3, qq, R2);
            }
            kin_mat_mul(T, R2, B);
            kin_pose_error(T, B, &pe, &re);
            {
                double dp = 0;
                for (r = 0; r < 3; r++) {
                    double d = B[4 * r + 3] - T[4 * r + 3];
                    dp += d * d;
                }
                CHECK(fabs(pe - sqrt(dp)) < 1e-15 && fabs(pe - sqrt(0.0014)) < 1e-14, "pose error position %g", pe);
            }
            CHECK(fabs(re - ang) < 1e-12 * fmax(1.0, ang) + 1e-15 * 0, "pose error angle %.17g, expected %.17g", re, ang);
        }
    }
    {
        /* 180 degree rotations: qw = 0 (the branches of the matrix -> quaternion conversion) */
        const double axes[4][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.6, 0, 0.8}};
        for (k = 0; k < 4; k++) {
            double q4[4] = {0, axes[k][0], axes[k][1], axes[k][2]}, T[16], back[4], p[3] = {0, 0, 0};
            kin_pose_from_quat(p, q4, T);
            kin_quat_from_pose(T, back);
            CHECK(fabs(back[0]) < 1e-15, "half turn: qw %g", back[0]);
            CHECK(fabs(fabs(back[1] * q4[1] + back[2] * q4[2] + back[3] * q4[3]) - 1) < 1e-14, "half turn axis %d", k);
        }
    }
    tap_end();
}

int main(void)
{
    test_fk_hand();
    test_jacobian();
    test_ik_round_trip();
    test_ik_brute_force();
    test_singular_wrist();
    test_singular_shoulder();
    test_singular_elbow();
    test_near_singular();
    test_limits();
    test_pose_helpers();
    return tap_done();
}
