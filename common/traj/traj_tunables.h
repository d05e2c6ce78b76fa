/* Tunables of the trajectory core (common/traj), with units, in one place.
 * The joint limits themselves are common/kin/ur5e_kin.h's; how these were
 * chosen is in common/traj/README.md. */
#ifndef TRAJ_TUNABLES_H
#define TRAJ_TUNABLES_H

/* Planned motion uses this fraction of the joint limits (executive and planner) [1]. */
#define TC_PLAN_LIMIT_FRACTION    0.9
/* Joint paths: largest deviation of a blend from the planned polyline, every joint [rad]. */
#define TC_BLEND_DEV_RAD          0.02
/* Segment durations grow by this factor per pass where a constraint fails [1]. */
#define TC_SLOW_FACTOR            1.02
/* Passes of the duration fit, at most [count]. */
#define TC_MAX_ITER               600
/* Candidate jerk-ramp fractions of a transition: TC_RHO_STEPS values up to 1/2 [count]. */
#define TC_RHO_STEPS              20

/* Lines: transit part (TCP) [m/s], [m/s^2], [m/s^3]. */
#define TC_LINE_TRANSIT_M_S       0.3
#define TC_LINE_ACC_M_S2          4.0
#define TC_LINE_JERK_M_S3         80.0
/* Lines: orientation change [rad/s], [rad/s^2], [rad/s^3]. */
#define TC_LINE_ROT_VEL_RAD_S     1.5
#define TC_LINE_ROT_ACC_RAD_S2    3.0
#define TC_LINE_ROT_JERK_RAD_S3   40.0
/* Contact zones: the last TC_CONTACT_ZONE_M before contact at the end of an
 * approach or insertion, the first after a pick or release at the start of a
 * lift or retreat, at TC_CONTACT_ZONE_M_S (or the plan's line speed if lower). */
#define TC_CONTACT_ZONE_M         0.002
#define TC_CONTACT_ZONE_M_S       0.03

#endif
