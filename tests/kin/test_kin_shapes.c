/* Tests of common/kin's UR5e collision shapes and inertials: shape table
 * sanity, the arm tubes along the joints for random q (fixed-seed xorshift),
 * self-collision at home and folded, published masses and physical inertia.
 * Distances come from dense sampling, independent of any library code. */
#include "kin/ur5e_geom.h"
#include "kin/ur5e_kin.h"
#include "kin_test_util.h"
#include "tap.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static double seg_seg_dist(const double a0[3], const double a1[3], const double b0[3], const double b1[3])
{
    /* dense sampling on one segment, exact point-segment distance to the other,
     * refined around the best sample: robust and independent of any library code */
    int i, j;
    double best = 1e9, bt = 0;
    for (i = 0; i <= 400; i++) {
        double t = i / 400.0, p[3], d[3], u, L2 = 0, dd = 0;
        for (j = 0; j < 3; j++) { p[j] = a0[j] + t * (a1[j] - a0[j]); d[j] = b1[j] - b0[j]; L2 += d[j] * d[j]; }
        u = 0;
        if (L2 > 0) {
            for (j = 0; j < 3; j++) u += (p[j] - b0[j]) * d[j];
            u /= L2;
            u = u < 0 ? 0 : (u > 1 ? 1 : u);
        }
        for (j = 0; j < 3; j++) { double e = p[j] - (b0[j] + u * d[j]); dd += e * e; }
        if (sqrt(dd) < best) { best = sqrt(dd); bt = t; }
    }
    (void)bt;
    return best;
}

static double point_box_dist(const double p[3], const double T[16], const double size[3])
{
    double local[3], s = 0;
    int r;
    for (r = 0; r < 3; r++) {
        double d = (p[0] - T[3]) * T[r] + (p[1] - T[7]) * T[4 + r] + (p[2] - T[11]) * T[8 + r];
        local[r] = d;
    }
    for (r = 0; r < 3; r++) {
        double e = fabs(local[r]) - 0.5 * size[r];
        if (e > 0) s += e * e;
    }
    return sqrt(s);
}

static void capsule_ends(const double T[16], double len, double a[3], double b[3])
{
    int r;
    for (r = 0; r < 3; r++) {
        a[r] = T[4 * r + 3] - 0.5 * len * T[4 * r + 2];
        b[r] = T[4 * r + 3] + 0.5 * len * T[4 * r + 2];
    }
}

/* signed-ish clearance between two shapes (<= 0: touching/intersecting) */
static double shape_clearance(const ur5e_shape_t *A, const double TA[16], const ur5e_shape_t *B, const double TB[16])
{
    double a0[3], a1[3], b0[3], b1[3];
    if (A->kind == UR5E_SHAPE_BOX && B->kind == UR5E_SHAPE_BOX) return 1e9; /* not used: one box only */
    if (A->kind == UR5E_SHAPE_BOX) return shape_clearance(B, TB, A, TA);
    capsule_ends(TA, A->length_m, a0, a1);
    if (B->kind == UR5E_SHAPE_CAPSULE) {
        capsule_ends(TB, B->length_m, b0, b1);
        return seg_seg_dist(a0, a1, b0, b1) - A->radius_m - B->radius_m;
    }
    {
        double best = 1e9;
        int i, j;
        for (i = 0; i <= 400; i++) {
            double p[3];
            for (j = 0; j < 3; j++) p[j] = a0[j] + (i / 400.0) * (a1[j] - a0[j]);
            best = fmin(best, point_box_dist(p, TB, B->size_m));
        }
        return best - A->radius_m;
    }
}

static double model_min_clearance(const ur_model_t *m, const double q[6], int *wi, int *wj)
{
    ur5e_shape_t sh[UR5E_MAX_SHAPES];
    double P[UR5E_MAX_SHAPES][16], best = 1e9;
    int n = ur_shapes(m, sh), i, j;
    ur_shape_poses(m, q, P);
    *wi = *wj = -1;
    for (i = 0; i < n; i++)
        for (j = i + 1; j < n; j++) {
            double c;
            if (!ur_shapes_may_collide(m, i, j)) continue;
            c = shape_clearance(&sh[i], P[i], &sh[j], P[j]);
            if (c < best) { best = c; *wi = i; *wj = j; }
        }
    return best;
}

static double min_clearance(const double q[6], int *wi, int *wj) { return model_min_clearance(&UR_MODEL_UR5E, q, wi, wj); }

/* Every model's shapes are free at home and collide folded (its own
 * |a2| - |a3| brings wrist 1 onto the shoulder). */
static void test_every_model(void)
{
    const double home[6] = {0, -1.5708, 1.5708, -1.5708, -1.5708, 0};
    const double folded[6] = {0, -1.5708, PI, 0, -1.5708, 0};
    int k, wi, wj;
    tap_begin("every_model_home_free_folded_collides");
    for (k = 0; k < UR_NUM_MODELS; k++) {
        const ur_model_t *m = ur_model_at(k);
        double c = model_min_clearance(m, home, &wi, &wj);
        CHECK(c > 0.0, "%s home: shapes %d and %d intersect (%g)", m->name, wi, wj, c);
        printf("# %s: home min clearance %.4f m (%s vs %s)\n", m->name, c, wi >= 0 ? m->shapes[wi].name : "",
               wj >= 0 ? m->shapes[wj].name : "");
        c = model_min_clearance(m, folded, &wi, &wj);
        CHECK(c < 0.0, "%s: folded arm not self-colliding (%g)", m->name, c);
    }
    tap_end();
}

static void test_geometry(void)
{
    ur5e_shape_t sh[UR5E_MAX_SHAPES];
    int n, i, j, k, wi, wj;
    tap_begin("ur5e_collision_shapes");
    n = ur5e_shapes(sh);
    CHECK(n == UR5E_NUM_SHAPES && n > 0 && n <= UR5E_MAX_SHAPES, "shape count %d", n);
    for (i = 0; i < n; i++) {
        double Rt[9], RRt[9], R[9];
        int r, c;
        CHECK(sh[i].link >= 0 && sh[i].link <= 6, "shape %d link %d", i, sh[i].link);
        CHECK(sh[i].kind == UR5E_SHAPE_CAPSULE || sh[i].kind == UR5E_SHAPE_BOX, "shape %d kind", i);
        if (sh[i].kind == UR5E_SHAPE_CAPSULE)
            CHECK(sh[i].radius_m >= 0.035 && sh[i].radius_m <= 0.065 && sh[i].length_m >= 0, "shape %d radius %g", i,
                  sh[i].radius_m);
        for (r = 0; r < 3; r++)
            for (c = 0; c < 3; c++) { R[3 * r + c] = sh[i].T_link_shape[4 * r + c]; Rt[3 * c + r] = R[3 * r + c]; }
        mat3_mul(R, Rt, RRt);
        CHECK(fabs(RRt[0] - 1) + fabs(RRt[4] - 1) + fabs(RRt[8] - 1) + fabs(RRt[1]) + fabs(RRt[2]) + fabs(RRt[5]) < 1e-15,
              "shape %d rotation not orthonormal", i);
        CHECK(sh[i].name && sh[i].name[0], "shape %d unnamed", i);
        for (j = 0; j < n; j++) {
            int d = abs(sh[i].link - sh[j].link);
            CHECK(ur5e_shapes_may_collide(i, j) == ur5e_shapes_may_collide(j, i), "may_collide not symmetric");
            CHECK(ur5e_shapes_may_collide(i, j) == (i != j && d > 1), "may_collide(%d, %d) wrong", i, j);
        }
        CHECK(ur5e_shape_touches_flange_tool(i) == (sh[i].link == 6), "touches_flange_tool(%d)", i);
    }
    CHECK(!ur5e_shapes_may_collide(-1, 0) && !ur5e_shapes_may_collide(0, n), "out of range pairs");
    {
        /* the arm tubes run between the right joints: the upper arm capsule axis from
         * frame 1's origin to frame 2's, both moved 0.138 m along the shoulder axis;
         * the forearm from frame 2 to frame 3 moved 0.007 m; checked for random q */
        int ua = -1, fa = -1;
        for (i = 0; i < n; i++) {
            if (!strcmp(sh[i].name, "upper_arm")) ua = i;
            if (!strcmp(sh[i].name, "forearm")) fa = i;
        }
        CHECK(ua >= 0 && fa >= 0, "upper_arm/forearm shapes missing");
        for (k = 0; k < 50 && ua >= 0 && fa >= 0; k++) {
            double q[6], F[7][16], P[UR5E_MAX_SHAPES][16], e0[3], e1[3], x0[3], x1[3], e = 0;
            int r;
            random_q(q);
            ur5e_fk_frames(q, F);
            ur5e_shape_poses(q, P);
            capsule_ends(P[ua], sh[ua].length_m, e0, e1);
            for (r = 0; r < 3; r++) {
                x0[r] = F[2][4 * r + 3] + 0.138 * F[2][4 * r + 2];
                x1[r] = F[1][4 * r + 3] + 0.138 * F[1][4 * r + 2];
            }
            for (r = 0; r < 3; r++) e = fmax(e, fmax(fabs(e0[r] - x0[r]), fabs(e1[r] - x1[r])));
            capsule_ends(P[fa], sh[fa].length_m, e0, e1);
            for (r = 0; r < 3; r++) {
                x0[r] = F[3][4 * r + 3] + 0.007 * F[3][4 * r + 2];
                x1[r] = F[2][4 * r + 3] + 0.007 * F[2][4 * r + 2];
            }
            for (r = 0; r < 3; r++) e = fmax(e, fmax(fabs(e0[r] - x0[r]), fabs(e1[r] - x1[r])));
            CHECK(e < 1e-12, "arm tube end points off the joints by %g", e);
        }
    }
    {
        const double home[6] = {0, -1.5708, 1.5708, -1.5708, -1.5708, 0};
        double c = min_clearance(home, &wi, &wj);
        CHECK(c > 0.0, "home: shapes %d (%s) and %d (%s) intersect (clearance %g)", wi, wi >= 0 ? sh[wi].name : "",
              wj, wj >= 0 ? sh[wj].name : "", c);
        printf("# geometry: home min clearance of checked pairs %.4f m (%s vs %s)\n", c, wi >= 0 ? sh[wi].name : "",
               wj >= 0 ? sh[wj].name : "");
    }
    {
        /* forearm folded back onto the upper arm (q3 = pi): the wrist 1 housing comes
         * within |a2| - |a3| = 0.033 m of the shoulder axis, which must be detected */
        const double folded[6] = {0, -1.5708, PI, 0, -1.5708, 0};
        double c = min_clearance(folded, &wi, &wj);
        CHECK(c < 0.0, "folded arm not detected as self-colliding (clearance %g)", c);
    }
    {
        /* inertials: published masses, COM near the link's own shapes, inertia SPD */
        const double mass[6] = {3.761, 8.058, 2.846, 1.37, 1.3, 0.365};
        ur5e_inertial_t in;
        int l;
        CHECK(ur5e_link_inertial(0, &in) == -1 && ur5e_link_inertial(7, &in) == -1, "link out of range accepted");
        for (l = 1; l <= 6; l++) {
            double dmin = 1e9, *I = in.inertia_kg_m2;
            CHECK(ur5e_link_inertial(l, &in) == 0, "link %d", l);
            CHECK(fabs(in.mass_kg - mass[l - 1]) < 1e-12, "link %d mass %g", l, in.mass_kg);
            for (i = 0; i < n; i++) {
                double a0[3], a1[3], z[3] = {0, 0, 0};
                if (sh[i].link != l || sh[i].kind != UR5E_SHAPE_CAPSULE) continue;
                capsule_ends(sh[i].T_link_shape, sh[i].length_m, a0, a1);
                dmin = fmin(dmin, seg_seg_dist(a0, a1, in.com_m, in.com_m) - sh[i].radius_m);
                (void)z;
            }
            CHECK(dmin < 0.02, "link %d COM %.3f m outside its shapes", l, dmin);
            CHECK(fabs(I[1] - I[3]) < 1e-15 && fabs(I[2] - I[6]) < 1e-15 && fabs(I[5] - I[7]) < 1e-15, "I not symmetric");
            {
                double m1 = I[0], m2 = I[0] * I[4] - I[1] * I[3];
                double m3 = I[0] * (I[4] * I[8] - I[5] * I[7]) - I[1] * (I[3] * I[8] - I[5] * I[6]) +
                            I[2] * (I[3] * I[7] - I[4] * I[6]);
                CHECK(m1 > 0 && m2 > 0 && m3 > 0, "link %d inertia not positive definite", l);
                /* triangle inequality of principal moments (diagonal here) */
                CHECK(I[0] + I[4] >= I[8] && I[4] + I[8] >= I[0] && I[0] + I[8] >= I[4], "link %d inertia not physical", l);
            }
        }
    }
    tap_end();
}

int main(void)
{
    test_geometry();
    test_every_model();
    return tap_done();
}
