/* UR5e inverse dynamics (recursive Newton-Euler): the joint torques that
 * gravity, the links' inertia and a payload at the flange need, for the
 * executive's contact detection and the tests. C99, no allocation.
 *
 * The arm's table is passed in (ur5e_dyn_model_t: any model of ur_model.h,
 * its DH geometry and its link inertials).
 * Everything is computed in the robot base frame; gravity is given in that
 * frame (g_base_m_s2, e.g. {0, 0, -UR5E_GRAVITY_M_S2} for an upright base).
 * Joint friction and motor inertia are not modelled (the sim has neither).
 */
#ifndef UR5E_DYN_H
#define UR5E_DYN_H

#include "kin/gripper.h"
#include "kin/ur5e_geom.h"

#ifdef __cplusplus
extern "C" {
#endif

#define UR5E_GRAVITY_M_S2 9.81   /* standard gravity used by the sim and the model [m/s^2] */

/* Hand masses (the sim's bodies and the model's lumped hand). */
#define GRIPPER_PALM_MASS_KG   0.6   /* palm + actuators [kg] */
#define GRIPPER_FINGER_MASS_KG 0.05  /* each finger [kg] */
#define GRIPPER_PAD_MASS_KG    0.01  /* each pad [kg] */

/* An arm's geometry and link inertials, link[i] = link i+1 in its DH frame
 * (link 6: the flange frame). */
typedef struct {
    const ur_model_t *arm;           /* DH table of the arm (common/kin/ur_model.h) */
    ur5e_inertial_t link[UR5E_DOF];
} ur5e_dyn_model_t;

/* The bare arm of a model (ur_link_inertial for links 1..6). Returns 0 or -1. */
int ur_dyn_model_init(ur5e_dyn_model_t *m, const ur_model_t *arm);
/* The bare UR5e. Returns 0 or -1. */
int ur5e_dyn_model_ur5e(ur5e_dyn_model_t *m);

/* Adds a rigid body to link 6: mass [kg], COM in the flange frame [m],
 * inertia about that COM in flange axes (row-major 3x3, NULL = a point mass)
 * [kg m^2]. Parallel-axis sum; m->link[5] stays about its new COM. Returns 0,
 * or -1 for a negative or non-finite mass. */
int ur5e_dyn_add_to_flange(ur5e_dyn_model_t *m, double mass_kg, const double com_m[3], const double inertia_kg_m2[9]);

/* The gripper as one rigid body fixed to the flange: palm, both fingers and
 * pads (GRIPPER_*_MASS_KG) as a uniform box of the palm's size (the sim's
 * kinematic-wrist lumping, sim/sim_world.cpp build_arm). */
int ur5e_dyn_add_gripper(ur5e_dyn_model_t *m, const gripper_params_t *gp);

/* tau = M(q) qdd + C(q, qd) qd + G(q) [N m] for link accelerations qdd_rad_s2
 * (NULL: zero velocity and acceleration terms with qd NULL too). */
void ur5e_inverse_dynamics(const ur5e_dyn_model_t *m, const double q_rad[UR5E_DOF], const double qd_rad_s[UR5E_DOF],
                           const double qdd_rad_s2[UR5E_DOF], const double g_base_m_s2[3], double tau_n_m[UR5E_DOF]);

#ifdef __cplusplus
}
#endif
#endif
