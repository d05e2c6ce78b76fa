/* One trajectory core for the executive and the planner (C99, no allocation,
 * bounded loops, fixed storage in the caller).
 *
 * A trajectory is a sequence of pieces in time. A piece is either a cruise
 * (constant velocity) or a velocity transition from va to vb over dur_s whose
 * normalised shape g(tau), tau in [0, 1], has a trapezoidal g' (acceleration)
 * with jerk ramps of fraction rho at both ends:
 *     v(t) = va + (vb - va) g(tau)           (a convex combination: |v| <= max(|va|, |vb|))
 *     a(t) = (vb - va) g'(tau) / T,          max g'  = 1 / (1 - rho)
 *     j(t) = (vb - va) g''(tau) / T^2,       max |g''| = 1 / (rho (1 - rho))
 * so that a transition's duration T is chosen per joint against the velocity,
 * acceleration and jerk limits in closed form (tc_transition_time).
 *
 * Joint polylines (tc_joint_build): every segment w_k -> w_k+1 is run at a
 * constant joint velocity V_k = (w_k+1 - w_k) / D_k; at an interior waypoint
 * the velocity changes from V_k-1 to V_k in one transition centred on the
 * waypoint (a blend), or the arm stops there (two transitions, through 0).
 * Every transition consumes T/2 of the duration D_k of each segment it
 * touches, so the path is exactly on the polyline outside the blends, passes
 * every stop exactly, and inside a blend deviates from the polyline by at most
 * T |V_k - V_k-1|_j / 8 per joint (g is convex on [0, 1/2]): that is the
 * deviation bound TC_BLEND_DEV_RAD checks. Segments are slowed (D_k grown)
 * where a blend would deviate too much or where a segment is too short for
 * its two half-transitions.
 *
 * Lines (tc_line_build): a 1-D profile of the path parameter s in [0, 1] with
 * plateaus: an optional slow contact zone at the start, the transit, an
 * optional slow contact zone at the end; every speed change lies wholly in the
 * faster plateau, so the zone speed holds everywhere in a zone.
 *
 * The tunables with units are in traj_tunables.h. */
#ifndef TRAJ_CORE_H
#define TRAJ_CORE_H

#include "traj_tunables.h"

#ifdef __cplusplus
extern "C" {
#endif

#define TC_MAX_DOF 6

typedef struct {
    double t0_s;                 /* start time within its trajectory [s] */
    double dur_s;                /* duration [s] (> 0) */
    double rho;                  /* jerk-ramp fraction of a transition [1]; 0 for a cruise */
    int stop_end;                /* 1: the motion is at rest at this piece's end (a stop) */
    double p0[TC_MAX_DOF];       /* position at the start [rad] or [1] */
    double va[TC_MAX_DOF];       /* velocity at the start [rad/s] or [1/s] */
    double vb[TC_MAX_DOF];       /* velocity at the end (= va for a cruise) */
} tc_piece_t;

/* Limits of one trajectory, per axis. */
typedef struct {
    int dim;                          /* axes used, 1 .. TC_MAX_DOF */
    double vel[TC_MAX_DOF];           /* [rad/s] or [1/s] */
    double acc[TC_MAX_DOF];           /* [rad/s^2] or [1/s^2] */
    double jerk[TC_MAX_DOF];          /* [rad/s^3] or [1/s^3] */
    double dev[TC_MAX_DOF];           /* blend deviation from the polyline [rad] (joint paths) */
} tc_limits_t;

/* Result codes. */
#define TC_OK        0
#define TC_EINVAL   -1   /* non-finite or non-positive input, dim out of range */
#define TC_ECAP     -2   /* more pieces than the caller's capacity */
#define TC_ENOCONV  -3   /* the segment durations did not settle within TC_MAX_ITER (never seen) */

/* Shortest transition from va to vb within the limits; *rho_out its jerk
 * ramp fraction. 0 when va == vb. */
double tc_transition_time(const tc_limits_t *lim, const double *va, const double *vb, double *rho_out);

/* Time-parameterise the joint polyline wp[0] (start, at rest) .. wp[n-1]
 * (end, at rest). stop[k] (k = 1 .. n-2; NULL: none) forces a stop at
 * interior waypoint k; zero-length segments are skipped. Writes at most cap
 * pieces to out, *n_out, and *duration_s. Returns TC_OK or an error. */
int tc_joint_build(const double (*wp)[TC_MAX_DOF], int n, const unsigned char *stop, const tc_limits_t *lim,
                   tc_piece_t *out, int cap, int *n_out, double *duration_s);

/* Upper bound on the pieces tc_joint_build writes for n waypoints. */
#define TC_JOINT_PIECES_MAX(n) (4 * (n) + 2)

/* A line's profile of s in [0, 1] from rest to rest: zone_start / zone_end
 * are the contact zones' lengths in s (0: none), v_zone the zone speed, lim
 * (dim 1) the transit limits in s. Writes at most cap (>= TC_LINE_PIECES_MAX)
 * pieces. */
int tc_line_build(double zone_start_s, double zone_end_s, double v_zone_s, const tc_limits_t *lim, tc_piece_t *out,
                  int cap, int *n_out, double *duration_s);
#define TC_LINE_PIECES_MAX 8

/* Position, velocity, acceleration and jerk at time t of the pieces (dim
 * axes); *hint is a piece index to start the search from (monotone time:
 * O(1) per call), updated. t past the end gives the last piece's end. Any of
 * qd, qdd, qddd may be NULL. */
void tc_eval(const tc_piece_t *pc, int n, int dim, double t, int *hint, double *q, double *qd, double *qdd,
             double *qddd);

/* The transition shape g(u), u in [0, 1], with jerk-ramp fraction rho in (0, 1/2]. */
double tc_shape(double rho, double u);

/* End time of the pieces [s]. */
double tc_duration(const tc_piece_t *pc, int n);

#ifdef __cplusplus
}
#endif
#endif
