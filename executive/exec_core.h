/* The executive's per-tick logic, free of I/O so that it can be tested
 * without a bus: segment sequencing, joint trajectories, the Jacobian
 * controller on line segments, grips, pause/resume, hold, and the one limit
 * layer every setpoint passes just before it leaves (exec_core_tick's last
 * step, exec_limit_layer()).
 * All storage is inside exec_core_t or the caller's traj_plan_t; nothing is
 * allocated. */
#ifndef EXEC_CORE_H
#define EXEC_CORE_H

#include <stdint.h>

#include "exec_limits.h"
#include "fsm.h"
#include "jctrl.h"
#include "observe.h"
#include "traj.h"
#include "wpf/wpf.h"

/* Fault codes: the LCM executive_status_t FAULT_* values. */
enum {
    EXEC_FAULT_NONE = 0,
    EXEC_FAULT_TRACKING_ERROR = 1,
    EXEC_FAULT_FEEDBACK_TIMEOUT = 2,
    EXEC_FAULT_HEARTBEAT_LOSS = 3,
    EXEC_FAULT_NODE_EMERGENCY = 4,
    EXEC_FAULT_ESTOP_COMMAND = 5,
    EXEC_FAULT_SIGNAL = 6,
    EXEC_FAULT_LIMIT = 7,
    EXEC_FAULT_SINGULARITY = 8,
    EXEC_FAULT_GRIP = 9,
    EXEC_FAULT_CAN_IO = 10,
    EXEC_FAULT_ABORT = 11,
    /* the arm node reports a model other than the plan's robot, or none
     * (executive_status_t allows codes above FAULT_ABORT) */
    EXEC_FAULT_ARM_MODEL = 12,
    EXEC_FAULT_CONTACT = 13,         /* external joint torque over its bound (supervise_contact) */
    /* an observed piece (before its pick, or in the hand before its place)
     * off by more than the plan's tolerance, or its corrected line not
     * feasible (observe.h) */
    EXEC_FAULT_OBSERVATION = 14
};

/* Operator commands: the LCM executive_command_t CMD_* values. */
typedef enum { EXEC_CMD_NONE = 0, EXEC_CMD_PAUSE = 1, EXEC_CMD_RESUME = 2, EXEC_CMD_ABORT = 3, EXEC_CMD_ESTOP = 4 } exec_cmd_t;

/* Feedback of one tick, assembled from the bus. */
typedef struct {
    int valid;                        /* a complete set was received at some point */
    int fresh;                        /* the set is new this tick */
    uint16_t counter;                 /* SYNC counter the set answers */
    double q_rad[UR5E_DOF];           /* measured joint positions [rad] */
    double qd_rad_s[UR5E_DOF];        /* measured joint velocities [rad/s] (25 Hz frames) */
    double effort_nm[UR5E_DOF];       /* measured joint torques [N m] (25 Hz frames) */
    uint16_t effort_counter;          /* SYNC counter of the newest complete effort sample */
    uint32_t effort_seq;              /* complete effort samples received so far [count] */
    double grip_width_m;              /* measured opening [m] */
    double grip_rotation_rad;         /* measured pad rotation [rad] */
    double grip_force_n;              /* measured grip force [N] */
    uint8_t grip_status;              /* UR5E_CAN_GRIP_STATUS_* bits */
} exec_feedback_t;

/* What leaves the executive each tick. */
typedef struct {
    double q_rad[UR5E_DOF];           /* commanded joint positions [rad] */
    double qd_rad_s[UR5E_DOF];        /* commanded joint velocity = (q - q_prev) / dt [rad/s] */
    double grip_width_m;              /* commanded opening [m] */
    double grip_rotation_rad;         /* commanded pad rotation [rad] */
    double grip_force_n;              /* commanded force limit [N] */
    double qdd_rad_s2[UR5E_DOF];      /* commanded joint acceleration = (qd - qd_prev) / dt [rad/s^2] */
} exec_setpoint_t;

/* Limits checked by the limit layer (the full hardware limits). */
typedef struct {
    double q_min_rad[UR5E_DOF], q_max_rad[UR5E_DOF];   /* position [rad] */
    double qd_max_rad_s[UR5E_DOF];                      /* velocity [rad/s] */
    double qdd_max_rad_s2[UR5E_DOF];                    /* acceleration [rad/s^2] */
    double qddd_max_rad_s3[UR5E_DOF];                   /* jerk [rad/s^3] (INFINITY: not checked, the hold) */
    double grip_width_max_m;                            /* [m] */
    double grip_rot_max_rad;                            /* [rad] */
    double following_max_rad[UR5E_DOF];                 /* |last setpoint - measured| while moving [rad] */
} exec_limits_t;

/* Results of the limit layer. */
enum {
    EXEC_LIMIT_OK = 0,          /* the setpoint may leave */
    EXEC_LIMIT_REFUSED = -1,    /* not finite, or outside the position / velocity / acceleration / gripper limits */
    EXEC_LIMIT_FOLLOWING = -2   /* legal, but too far from the measured position (arm blocked or lagging) */
};

/* Where the hold after FAULT / ESTOP is (exec_core_hold_state). */
typedef enum {
    EXEC_HOLD_NONE = 0,      /* not in FAULT / ESTOP */
    EXEC_HOLD_RAMPING,       /* the commanded velocity is still decelerating */
    EXEC_HOLD_SETTLING,      /* commanded at rest, the measured arm not (yet) */
    EXEC_HOLD_AT_REST,       /* commanded at rest, measured speeds below EXEC_REST_QD_RAD_S */
    EXEC_HOLD_TIMEOUT        /* EXEC_HOLD_MAX_TICKS hold ticks without reaching rest */
} exec_hold_state_t;

typedef struct {
    const wpf_plan_t *plan;       /* the loaded plan (caller's storage) */
    traj_plan_t *traj;            /* its joint intervals (caller's storage) */
    jctrl_params_t jc;            /* Jacobian controller parameters */
    exec_limits_t limits;         /* limit layer */
    double dt;                    /* tick period [s] */
    double speed_scale;           /* --speed-scale F in (0, 1]: joint vel x F, acc x F^2; line speed x F [1] */
    fsm_t fsm;

    /* segment execution */
    int seg;                      /* current segment, -1 before the first, num_segments when finished */
    int seg_entered;              /* the current segment's start actions ran */
    int interval;                 /* joint segment: current interval */
    traj_interval_t iv;           /* joint segment: current interval (start = actual position) */
    line_ref_t line;              /* line segment: reference */
    sprofile_t prof;              /* active path-parameter profile */
    double prof_t;                /* time into prof [s] */
    double s, ds;                 /* path parameter and its rate [1], [1/s] */
    double traj_t;                /* joint / line segment: time along its pieces [s] */
    int traj_hint;                /* piece index of the last evaluation */
    double rate;                  /* pause/resume: trajectory time per loop time [1] */
    double rate_from, rate_to;    /* the ramp of rate in progress [1] */
    double rate_t;                /* time into it [s] */
    double pause_ramp_s;          /* duration of a pause or resume ramp (exec_core_init) [s] */
    int stopping;                 /* PAUSED: prof is a stop profile */
    int resume_pending;           /* RESUME arrived while still decelerating */
    int settling;                 /* line: 1 reference at the target, waiting for the arm; 2 braking to rest */
    double brake_t;               /* line: time into the brake [s] */
    double brake_v0[UR5E_DOF];    /* line: velocity and acceleration when the brake began [rad/s], [rad/s^2] */
    double brake_a0[UR5E_DOF];
    double settle_t;              /* line: time spent settling [s] */
    long grip_ticks;              /* grip: ticks since the command */
    int grip_overlap;             /* grip: this one runs during the next joint transit */
    int grip_pending;             /* an overlapped grip not yet reached */
    int grip_pending_seg;         /* its segment */
    uint16_t grip_counter;        /* grip: SYNC counter of the first grip setpoint */
    uint16_t counter;             /* SYNC counter of this tick's setpoints (set by the caller) */
    char held_piece;              /* piece held according to the events, 0 = none */
    obs_state_t obs;              /* observations in the loop: the corrections (observe.h) */
    int obs_waiting;              /* pick event: waiting for the in-hand observations */
    int obs_walk;                 /* line: the corrected line is being walked with IK (the arm holds) */
    int obs_walk_i;               /* samples walked */
    double obs_walk_q[UR5E_DOF];  /* the IK branch at the last sample [rad] */

    /* outputs and limit-layer memory */
    exec_setpoint_t sp;           /* last setpoint that left */
    int have_sp;                  /* sp is valid */
    double sent_q_rad[EXEC_SENT_HISTORY][UR5E_DOF]; /* joint setpoints of the last ticks, by counter % N [rad] */
    uint16_t sent_counter[EXEC_SENT_HISTORY];       /* the SYNC counter each was sent with */
    uint8_t sent_valid[EXEC_SENT_HISTORY];          /* 1: the slot holds a setpoint that left */

    /* telemetry */
    long tick;                            /* ticks run [count] */
    double tracking_pos_m;                /* line tracking error now [m] */
    double tracking_rot_rad;              /* [rad] */
    double tracking_pos_max_m;            /* largest on any line so far [m] */
    double tracking_rot_max_rad;          /* [rad] */
    double sigma_min;                     /* last sigma_min of the Jacobian on a line [m/rad] */
    long line_settle_timeouts;            /* lines that ended by the settle timeout [count] */
    double following_rad;                 /* joint following error this tick, largest joint [rad] */
    double following_max_rad;             /* largest while moving so far [rad] */
    int following_max_joint;              /* joint (0-based) of following_max_rad */
    double meas_speed_rad_s;              /* largest measured joint speed of the last fresh set [rad/s] */
    double meas_q_prev_rad[UR5E_DOF];     /* measured positions of the previous fresh set [rad] */
    uint16_t meas_counter_prev;           /* its SYNC counter */
    int have_meas_prev;                   /* meas_q_prev_rad is valid */
    long hold_ticks;                      /* ticks run in FAULT / ESTOP [count] */
    long rest_sets;                       /* consecutive fresh sets at rest in the hold [count] */
    int fault_code;                       /* EXEC_FAULT_*; EXEC_FAULT_NONE when none */
    int fault_emcy_code;                  /* CAN emergency code, 0 when none */
    int fault_node;                       /* CAN node id, 0 when none */
    char fault_text[256];                 /* why */
    int fault_new;                        /* set when a fault was just raised (caller clears) */
} exec_core_t;

/* Load-time preparation: times every segment (traj_plan_time) and validates every line
 * segment along its length (reachable by a continuous IK branch from its
 * planned start, within limits, sigma_min above the singular threshold).
 * Returns 0, or -1 with err naming the plan line. */
int exec_core_init(exec_core_t *c, const wpf_plan_t *plan, traj_plan_t *traj, double dt, wpf_error_t *err);
/* The same at a speed scale F (a teach pendant's speed slider): joint
 * segments are time-parameterised with the planned velocity limits x F and
 * acceleration limits x F^2, line segments' path profiles likewise (speed x F,
 * acceleration x F^2), so every motion keeps its path and its shape and only
 * takes 1/F as long. Grip segments are unchanged; the limit layer and the
 * hold after a fault keep the real (unscaled) limits. exec_core_init is
 * F = 1. F outside (0, 1] is refused (-1, err->line 0). */
int exec_core_init_scaled(exec_core_t *c, const wpf_plan_t *plan, traj_plan_t *traj, double dt, double speed_scale,
                          wpf_error_t *err);
/* The joint limits the parameterisation runs under: the arm's limits x
 * EXEC_PLAN_LIMIT_FRACTION, velocity x F, acceleration x F^2, jerk x F^3. */
void exec_plan_limits(const ur_model_t *arm, double speed_scale, double vel_max_rad_s[UR5E_DOF],
                      double acc_max_rad_s2[UR5E_DOF], double jerk_max_rad_s3[UR5E_DOF]);

/* INIT -> READY: the first feedback arrived. Checks the arm is at the plan's
 * home (EXEC_HOME_TOL_RAD) and takes the measured state as the first
 * setpoint. Returns 0, or -1 after raising a fault. */
int exec_core_ready(exec_core_t *c, const exec_feedback_t *fb);
/* READY -> RUNNING. Returns 0 or -1 (refused by the state machine). */
int exec_core_start(exec_core_t *c);

/* One tick: apply the operator command, advance the plan, compute the
 * setpoint, pass it through the limit layer. Writes *out (the setpoint to
 * send; valid whenever the state is not INIT). Returns 0, or -1 when there is
 * nothing to send (INIT). */
int exec_core_tick(exec_core_t *c, const exec_feedback_t *fb, exec_cmd_t cmd, exec_setpoint_t *out);

/* Raise a fault from outside (bus, signals): the state goes to FAULT (or
 * ESTOP for EXEC_FAULT_ESTOP_COMMAND) and the arm holds. Keeps the first
 * fault's reason. */
void exec_core_fault(exec_core_t *c, int code, int emcy_code, int node, const char *fmt, ...)
    __attribute__((format(printf, 5, 6)));

/* The limit layer: finite, inside position limits, inside velocity and
 * acceleration limits relative to the previous setpoint, and (when q_meas_rad
 * is not NULL: moving, fresh feedback) the measured position within the joint
 * following bound of the setpoint it answers: q_cmd_meas_rad, the setpoint
 * sent with the measurement's SYNC counter, or when that is NULL the previous
 * setpoint (the last that left). Returns EXEC_LIMIT_OK, or EXEC_LIMIT_REFUSED /
 * EXEC_LIMIT_FOLLOWING with why filled. Exposed for tests; exec_core_tick
 * calls it on every setpoint. */
int exec_limit_layer(const exec_limits_t *lim, const exec_setpoint_t *prev, const exec_setpoint_t *sp,
                     const double *q_meas_rad, const double *q_cmd_meas_rad, double dt, char *why, int why_len);

/* The hold after FAULT / ESTOP (updated by exec_core_tick from the feedback):
 * the caller keeps ticking while it is EXEC_HOLD_RAMPING or
 * EXEC_HOLD_SETTLING. */
exec_hold_state_t exec_core_hold_state(const exec_core_t *c);

/* An observation of the pieces (PIECE_OBSERVATIONS, decoded by the caller):
 * taken into the corrections when the plan has a `tolerance` (observe.h). */
void exec_core_observe(exec_core_t *c, const verify_observation_t *m);
/* Internal to the core (exec_core_obs.c): a line's entry corrects its target
 * T1 (0, or -1 after raising EXEC_FAULT_OBSERVATION) and starts the IK walk
 * of a moved line, which runs a few samples a tick (1 while walking, 0 done,
 * -1 after the fault); a pick begins the
 * wait for the in-hand observations, and the wait is 1 while it goes on. */
int exec_core_obs_line(exec_core_t *c, double T1[16]);
int exec_core_obs_walk(exec_core_t *c);
void exec_core_obs_pick_begin(exec_core_t *c);
int exec_core_obs_pick_wait(exec_core_t *c, const exec_feedback_t *fb);

/* Progress through the current segment and the plan, 0..1. */
double exec_core_segment_progress(const exec_core_t *c);
double exec_core_plan_progress(const exec_core_t *c);

#endif
