/* Payload-aware limits while holding a piece (issue 16 section 3): the TCP
 * acceleration a friction grasp carries without slipping.
 *
 * Two pads each press on the piece with the grip force F; Coulomb
 * coefficient mu. The pads carry the load f = m (g + a) (the worst case:
 * the acceleration a along gravity) and its moment about the grip's contact
 * centre, tau = f r (r: the lever arm from the pads' centre to the piece's
 * centre of mass, across the closing axis). A pad patch's friction limit
 * surface is taken as the ellipse (f / f_max)^2 + (tau / tau_max)^2 <= 1
 * with f_max = 2 mu F and tau_max = 2 mu F rho (rho: the patch's torsion
 * radius, grasp_pad_torsion_radius_m). With a safety factor SF:
 *     m (g + a) sqrt(1 + (r / rho)^2) <= 2 mu F / SF
 *  => a_max = 2 mu F / (SF m sqrt(1 + (r / rho)^2)) - g, at least 0
 * (0: the grasp does not even hold the piece still with that margin). */
#ifndef GRASP_LIMITS_H
#define GRASP_LIMITS_H

#ifdef __cplusplus
extern "C" {
#endif

#define GRASP_SAFETY_FACTOR 2.0   /* friction used at most 1/SF of its limit [-] */
#define GRASP_GRAVITY_M_S2  9.81  /* [m/s^2] */

typedef struct {
    double mu;              /* pad-piece Coulomb coefficient [-] */
    double grip_force_n;    /* normal force of each pad [N] */
    double mass_kg;         /* held piece [kg] */
    double lever_m;         /* pads' centre to the piece's centre of mass, across the closing axis [m] */
    double pad_radius_m;    /* torsion radius of the pad patch [m] (grasp_pad_torsion_radius_m) */
    double safety_factor;   /* >= 1 [-] (GRASP_SAFETY_FACTOR) */
} grasp_load_t;

/* The largest TCP acceleration [m/s^2] the grasp carries; -1 for bad input
 * (a value not finite, mu, force, mass, radius <= 0, lever < 0, SF < 1). */
double grasp_tcp_acc_limit_m_s2(const grasp_load_t *g);

/* The least grip force [N] that holds the piece at acceleration acc_m_s2
 * with the safety factor (the same model solved for F); -1 for bad input. */
double grasp_force_needed_n(const grasp_load_t *g, double acc_m_s2);

/* Torsion radius of a uniformly pressed a x b rectangle: the mean distance
 * of its points from its centre, which is what the torsional friction
 * tau_max = mu N rho needs; a square of side s gives 0.3826 s [m]. */
double grasp_pad_torsion_radius_m(double a_m, double b_m);

#ifdef __cplusplus
}
#endif
#endif
