#include "grasp_limits.h"

#include <math.h>

static int bad(const grasp_load_t *g)
{
    return !g || !isfinite(g->mu) || !isfinite(g->grip_force_n) || !isfinite(g->mass_kg) || !isfinite(g->lever_m) ||
           !isfinite(g->pad_radius_m) || !isfinite(g->safety_factor) || g->mu <= 0.0 || g->grip_force_n <= 0.0 ||
           g->mass_kg <= 0.0 || g->lever_m < 0.0 || g->pad_radius_m <= 0.0 || g->safety_factor < 1.0;
}

/* sqrt(1 + (r / rho)^2): how much the moment adds to the load on the limit surface. */
static double moment_factor(const grasp_load_t *g)
{
    const double k = g->lever_m / g->pad_radius_m;
    return sqrt(1.0 + k * k);
}

double grasp_tcp_acc_limit_m_s2(const grasp_load_t *g)
{
    if (bad(g)) return -1.0;
    const double a = 2.0 * g->mu * g->grip_force_n / (g->safety_factor * g->mass_kg * moment_factor(g)) -
                     GRASP_GRAVITY_M_S2;
    return a > 0.0 ? a : 0.0;
}

double grasp_force_needed_n(const grasp_load_t *g, double acc_m_s2)
{
    grasp_load_t h;
    if (!g || !isfinite(acc_m_s2) || acc_m_s2 < 0.0) return -1.0;
    h = *g;
    h.grip_force_n = 1.0;  /* any valid value: the force is solved for */
    if (bad(&h)) return -1.0;
    return g->safety_factor * g->mass_kg * (GRASP_GRAVITY_M_S2 + acc_m_s2) * moment_factor(g) / (2.0 * g->mu);
}

double grasp_pad_torsion_radius_m(double a_m, double b_m)
{
    /* Mean of sqrt(x^2 + y^2) over the rectangle, by the midpoint rule on a
     * 64 x 64 grid (within 1e-4 relative of the closed form; no allocation). */
    const int n = 64;
    double sum = 0.0;
    int i, j;
    if (!(a_m > 0.0) || !(b_m > 0.0) || !isfinite(a_m) || !isfinite(b_m)) return -1.0;
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++) {
            const double x = ((i + 0.5) / n - 0.5) * a_m, y = ((j + 0.5) / n - 0.5) * b_m;
            sum += sqrt(x * x + y * y);
        }
    return sum / (double)(n * n);
}
