/* common/kin/grasp_limits: the friction grasp's TCP acceleration limit
 * against values worked out here by other means: the square's torsion radius
 * against its closed form, the limit and the force needed as inverses of
 * each other, the limit-surface ellipse at the limit (load and moment use up
 * exactly 1/SF of the friction), monotonic in each input, bad input. */
#include <math.h>
#include <stdio.h>

#include "kin/grasp_limits.h"
#include "tap.h"

int main(void)
{
    tap_begin("grasp_limits: torsion radius, limit, its inverse, the ellipse, bad input");
    /* Square of side s: rho = s (sqrt 2 + ln(1 + sqrt 2)) / 6 (closed form of the mean distance). */
    const double s = 0.03, rho_exact = s * (sqrt(2.0) + log(1.0 + sqrt(2.0))) / 6.0;
    const double rho = grasp_pad_torsion_radius_m(s, s);
    CHECK(fabs(rho - rho_exact) < 1e-4 * rho_exact, "square torsion radius %.6g m, closed form %.6g", rho, rho_exact);
    grasp_load_t g = {1.0, 20.0, 0.0756, 0.03, rho, GRASP_SAFETY_FACTOR};
    const double a = grasp_tcp_acc_limit_m_s2(&g);
    const double f = grasp_force_needed_n(&g, a);
    CHECK(a > 0 && fabs(f - g.grip_force_n) < 1e-9 * g.grip_force_n, "limit %.4g m/s^2, force needed there %.6g N", a, f);
    /* At the limit the load and its moment sit on the ellipse scaled by 1/SF. */
    const double load = g.mass_kg * (GRASP_GRAVITY_M_S2 + a), fm = 2.0 * g.mu * g.grip_force_n;
    const double e = sqrt(pow(load / fm, 2) + pow(load * g.lever_m / (fm * rho), 2));
    CHECK(fabs(e - 1.0 / g.safety_factor) < 1e-12, "limit surface use %.12f (1/SF = %.3f)", e, 1.0 / g.safety_factor);
    /* No lever: the plain Coulomb bound 2 mu F / (SF m) - g. */
    grasp_load_t g0 = g;
    g0.lever_m = 0.0;
    CHECK(fabs(grasp_tcp_acc_limit_m_s2(&g0) - (2.0 * 20.0 / (2.0 * 0.0756) - 9.81)) < 1e-9, "no lever: %.6g",
          grasp_tcp_acc_limit_m_s2(&g0));
    grasp_load_t more = g, heavier = g, longer = g;
    more.grip_force_n *= 1.5;
    heavier.mass_kg *= 1.5;
    longer.lever_m *= 1.5;
    CHECK(grasp_tcp_acc_limit_m_s2(&more) > a && grasp_tcp_acc_limit_m_s2(&heavier) < a &&
              grasp_tcp_acc_limit_m_s2(&longer) < a, "not monotonic");
    grasp_load_t weak = g;
    weak.grip_force_n = 0.5 * grasp_force_needed_n(&g, 0.0);
    CHECK(grasp_tcp_acc_limit_m_s2(&weak) == 0.0, "a grip too weak to hold still: %.3g", grasp_tcp_acc_limit_m_s2(&weak));
    grasp_load_t b1 = g, b2 = g, b3 = g;
    b1.mu = 0;
    b2.safety_factor = 0.5;
    b3.mass_kg = NAN;
    CHECK(grasp_tcp_acc_limit_m_s2(&b1) == -1.0 && grasp_tcp_acc_limit_m_s2(&b2) == -1.0 &&
              grasp_tcp_acc_limit_m_s2(&b3) == -1.0 && grasp_force_needed_n(&g, -1.0) == -1.0 &&
              grasp_pad_torsion_radius_m(0.0, 1.0) == -1.0,
          "bad input accepted");
    printf("# 20 N per pad, mu 1, 75.6 g, lever 30 mm, 30 mm pad (rho %.2f mm), SF %.0f: %.1f m/s^2; holds still from %.2f N\n",
           rho * 1e3, GRASP_SAFETY_FACTOR, a, grasp_force_needed_n(&g, 0.0));
    tap_end();
    return tap_done();
}
