/* Time parameterisation of the plan's joint segments.
 *
 * A joint segment is a polyline in joint space through its waypoints; the
 * planner collision-checked exactly those straight lines, so the executive
 * follows them exactly. Each interval a -> b is parameterised by a path
 * parameter s in [0, 1], q = a + s (b - a), with a time-optimal trapezoidal
 * profile s(t) whose limits make every joint respect its velocity and
 * acceleration limit (synchronised: all joints start and stop together).
 * Continuous joint velocity through a corner of a polyline is only possible at
 * zero speed, so the profile comes to rest at every waypoint: the velocity is
 * continuous everywhere and each interval ends exactly at its waypoint.
 *
 * Sampling at the ticks preserves the limits: a sampled velocity is the mean
 * of the continuous one over a tick, a second difference the mean of the
 * acceleration. Each interval's last tick is the waypoint itself (s = 1).
 *
 * The same 1-D profile drives line segments (s along the Cartesian line) and
 * pause/resume: pausing replaces the profile by a stop at full deceleration
 * from the current (s, ds/dt) (it stays on the path); resuming starts a new
 * trapezoid from the current s at rest. */
#ifndef EXEC_TRAJ_H
#define EXEC_TRAJ_H

#include <stddef.h>

#include "traj/traj_core.h"
#include "wpf/wpf.h"

/* A 1-D profile of the path parameter s. */
typedef struct {
    double s_start;      /* s at t = 0 [1] */
    double s_end;        /* s at t >= duration [1] */
    double v_start;      /* ds/dt at t = 0 [1/s] (0 for a move, > 0 for a stop) */
    double acc;          /* |d2s/dt2| during acceleration and deceleration [1/s^2] */
    double v_peak;       /* cruise (or peak) ds/dt [1/s] */
    double t_acc;        /* duration of the acceleration phase [s] */
    double t_cruise;     /* duration of the cruise phase [s] */
    double t_dec;        /* duration of the deceleration phase [s] */
    double duration;     /* t_acc + t_cruise + t_dec [s] */
} sprofile_t;

/* Move from s0 to s1 >= s0 starting and ending at rest with |ds/dt| <= vmax,
 * |d2s/dt2| <= amax. Returns 0, or -1 on invalid arguments (non-finite,
 * vmax or amax <= 0, s1 < s0). */
int sprofile_move(sprofile_t *p, double s0, double s1, double vmax, double amax);
/* Stop from s0 moving at v0 >= 0 with deceleration amax. */
int sprofile_stop(sprofile_t *p, double s0, double v0, double amax);
/* s and ds/dt at time t >= 0 since the profile's start. At t >= duration s is
 * exactly s_end. */
void sprofile_eval(const sprofile_t *p, double t, double *s, double *ds_dt);

/* One interval of a joint segment, precomputed at load time. */
typedef struct {
    double q_start[UR5E_DOF];   /* interval start [rad] (planned; see traj_interval_from) */
    double q_end[UR5E_DOF];     /* interval end = the waypoint [rad] */
    double s_vel_max;           /* path-parameter velocity limit [1/s] */
    double s_acc_max;           /* path-parameter acceleration limit [1/s^2] */
    sprofile_t profile;         /* move 0 -> 1 */
} traj_interval_t;

/* Pieces of the whole plan (common/traj): per joint segment
 * TC_JOINT_PIECES_MAX(waypoints + 1), per line TC_LINE_PIECES_MAX. */
#define TRAJ_MAX_PIECES (4 * WPF_MAX_WAYPOINTS + (6 + TC_LINE_PIECES_MAX) * WPF_MAX_SEGMENTS)

/* The timing of one segment of the plan (joint and line segments). */
typedef struct {
    int first_piece;          /* index into traj_plan_t.pieces, -1: no pieces (grip, event) */
    int cap_pieces;           /* pieces reserved there */
    int num_pieces;           /* pieces in use */
    double duration_s;        /* this timing's duration [s] */
    double trapezoid_s;       /* the old timing (a trapezoid per waypoint / per line) [s] */
    double zone_start_m;      /* line: slow contact zone at the start (0: none) [m] */
    double zone_end_m;        /* line: ... at the end [m] */
    double zone_speed_m_s;    /* line: speed in the zones [m/s] */
    double transit_m_s;       /* line: transit speed [m/s] */
    int stops;                /* joint: stops (the end included) */
} traj_seg_t;

/* All joint intervals of a plan, in segment order (fixed storage). */
typedef struct {
    int num_intervals;
    traj_interval_t intervals[WPF_MAX_WAYPOINTS];
    int first_interval[WPF_MAX_SEGMENTS];   /* per segment: index of its first interval, -1 if not joint */
    double vel_max_rad_s[UR5E_DOF];          /* limits planned with [rad/s] */
    double acc_max_rad_s2[UR5E_DOF];         /* [rad/s^2] */
    double total_duration_s;                 /* sum of the old joint intervals' durations [s] */
    double joint_duration_s;                 /* sum of the joint segments' durations, the timing that runs [s] */
    /* The timing that runs (common/traj). */
    double jerk_max_rad_s3[UR5E_DOF];        /* [rad/s^3] */
    double speed_scale;                      /* [1] */
    int num_pieces;
    tc_piece_t pieces[TRAJ_MAX_PIECES];
    traj_seg_t seg[WPF_MAX_SEGMENTS];
} traj_plan_t;

/* Joint limits of the timing that runs (traj_plan_time's vel, acc, jerk). */
void traj_joint_limits(const traj_plan_t *tp, tc_limits_t *lim);
/* (Re)build the pieces of joint segment i of the plan from q_start (at load:
 * the planned start; at run time: the commanded position). Returns 0 or -1. */
int traj_joint_pieces(traj_plan_t *tp, const wpf_plan_t *plan, int i, const double q_start[UR5E_DOF]);
/* Contact zones of line segment i: the plan's `contact` line, or without one
 * (v1 plans from before it) inferred from its neighbours: the end when a
 * closing grip, a pick or a place follows; the start after a pick, a place
 * or a grip. */
void traj_line_zones(const wpf_plan_t *plan, int i, int *zone_start, int *zone_end);
/* Build the pieces of line segment i: length [m], rotation [rad], the
 * largest |dq_j/ds| along it [rad] (IK samples). Returns 0 or -1. */
int traj_line_pieces(traj_plan_t *tp, const wpf_plan_t *plan, int i, double length_m, double angle_rad,
                     const double dq_ds_max[UR5E_DOF]);
/* Sum of the new timing over the plan, and of the old one [s] (motion only). */
void traj_totals(const traj_plan_t *tp, const wpf_plan_t *plan, double *new_s, double *old_s);
/* Estimated robot time of the plan's grips [s] (EXEC_GRIP_PREDICT_*): each
 * is waited for, an overlapped one only for what outlasts its transit. */
double traj_grip_estimate(const traj_plan_t *tp, const wpf_plan_t *plan);
/* The per-segment timing as JSON into buf (kind, plan line, duration, stop
 * flags, line zones). Returns 0, or -1 when cap is too small. */
int traj_timing_json(const traj_plan_t *tp, const wpf_plan_t *plan, char *buf, size_t cap, size_t *len_out);

/* Build the interval table: each joint segment starts where the plan says the
 * previous motion ended (home, the last waypoint, a line's q). Returns 0 or
 * -1 with err filled (line of the offending segment). */
int traj_plan_build(const wpf_plan_t *plan, const double vel_max_rad_s[UR5E_DOF],
                    const double acc_max_rad_s2[UR5E_DOF], traj_plan_t *tp, wpf_error_t *err);
/* The timing that runs (common/traj) at plan load: the limits, then every
 * joint segment's pieces from its planned start (jerk limit jerk_max). Lines
 * are timed by the caller (traj_line_pieces: it knows their geometry). The
 * old interval table is left empty. Returns 0 or -1 with err filled. */
int traj_plan_time(const wpf_plan_t *plan, const double vel_max_rad_s[UR5E_DOF],
                   const double acc_max_rad_s2[UR5E_DOF], const double jerk_max_rad_s3[UR5E_DOF],
                   double speed_scale, traj_plan_t *tp, wpf_error_t *err);
/* The old timing for comparison (--check): traj_plan_build with tp's limits,
 * and each joint segment's trapezoid_s. After traj_plan_time. */
int traj_plan_trapezoids(const wpf_plan_t *plan, traj_plan_t *tp, wpf_error_t *err);

/* (Re)compute an interval from q_start to q_end (used at run time when the
 * actual start differs from the planned one). Returns 0 or -1 (non-finite). */
int traj_interval_from(traj_interval_t *iv, const double q_start[UR5E_DOF], const double q_end[UR5E_DOF],
                       const double vel_max_rad_s[UR5E_DOF], const double acc_max_rad_s2[UR5E_DOF]);

/* Joint position and velocity of an interval at path parameter s, ds/dt. At
 * s == 1 the position is exactly q_end. */
void traj_interval_eval(const traj_interval_t *iv, double s, double ds_dt, double q[UR5E_DOF],
                        double qd[UR5E_DOF]);

/* Number of ticks of period dt the profile needs (its last tick has s = s_end). */
long sprofile_ticks(const sprofile_t *p, double dt);

#endif
