/* The planner's fast paths in common/kin agree with the general code:
 * ur5e_sigma_min_above (one Cholesky) with ur5e_sigma_min (Jacobi sweeps)
 * on either side of the threshold, and kin_mat_mul's rigid-transform path
 * with a plain 4x4 product (and a non-rigid product still general).
 * Deterministic (fixed-seed xorshift of kin_test_util.h). */
#include "kin/ur5e_kin.h"
#include "kin/ur_model.h"
#include "kin_test_util.h"
#include "tap.h"

#include <math.h>
#include <stdio.h>

static void plain_mul(const double A[16], const double B[16], double C[16])
{
    for (int r = 0; r < 4; r++)
        for (int c = 0; c < 4; c++) {
            double s = 0.0;
            for (int k = 0; k < 4; k++) s += A[4 * r + k] * B[4 * k + c];
            C[4 * r + c] = s;
        }
}

static void test_sigma_above(void)
{
    tap_begin("sigma_min_above_matches_sigma_min");
    const ur_model_t *models[4] = {&UR_MODEL_UR3E, &UR_MODEL_UR5E, &UR_MODEL_UR10E, &UR_MODEL_UR16E};
    int near = 0, n = 0;
    for (int mi = 0; mi < 4; mi++)
        for (int k = 0; k < 5000; k++) {
            double q[6], J[36];
            random_q(q);
            if (k % 5 == 0) q[4] = rnd_range(-0.05, 0.05);   /* near the wrist singularity */
            ur_jacobian(models[mi], q, NULL, J);
            const double sig = ur5e_sigma_min(J);
            /* thresholds just below and above this q's own value, and the planner's */
            const double ts[3] = {sig * (1.0 - 1e-6), sig * (1.0 + 1e-6), UR5E_SIGMA_LINE_PLAN_M};
            for (int t = 0; t < 3; t++) {
                /* near 0 both are rounding (sigma^2 ~ 1e-16 of J^T J): relative margins from 1 mm/rad */
                if (sig < 1e-3 && t < 2) continue;
                const int want = sig > ts[t];
                n++;
                near += fabs(sig - UR5E_SIGMA_LINE_PLAN_M) < 0.01;
                CHECK(ur5e_sigma_min_above(J, ts[t]) == want, "%s q#%d: sigma %.9g, threshold %.9g: above %d, want %d",
                      models[mi]->name, k, sig, ts[t], ur5e_sigma_min_above(J, ts[t]), want);
            }
        }
    printf("# %d threshold tests, %d of them within 0.01 of the planner's threshold\n", n, near);
    CHECK(near > 100, "too few samples near the threshold: %d", near);
    tap_end();
}

static void test_mat_mul(void)
{
    tap_begin("kin_mat_mul_rigid_path_equals_plain_product");
    double worst = 0.0;
    for (int k = 0; k < 2000; k++) {
        double q[6], F[UR5E_DOF + 1][16], A[16], B[16], C[16], P[16];
        random_q(q);
        ur_fk_frames(&UR_MODEL_UR10E, q, F);
        for (int i = 0; i < 16; i++) {
            A[i] = F[3][i];
            B[i] = F[6][i];
        }
        kin_mat_mul(A, B, C);
        plain_mul(A, B, P);
        for (int i = 0; i < 16; i++) worst = fmax(worst, fabs(C[i] - P[i]));
        /* a projective bottom row takes the general path */
        A[12] = 0.1;
        A[15] = 2.0;
        kin_mat_mul(A, B, C);
        plain_mul(A, B, P);
        for (int i = 0; i < 16; i++) CHECK(C[i] == P[i], "non-rigid product entry %d: %g vs %g", i, C[i], P[i]);
    }
    CHECK(worst < 1e-15, "rigid path differs from the plain product by %g", worst);
    printf("# rigid path: largest difference to the plain product %.3g\n", worst);
    tap_end();
}

int main(void)
{
    test_sigma_above();
    test_mat_mul();
    return tap_done();
}
