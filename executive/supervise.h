/* Supervision of the nodes and of the feedback, without a bus: each rule
 * takes the time and the node table (can_io fills it from heartbeats) as
 * inputs and returns the fault to raise, so tests drive it directly
 * (tests/executive/test_supervise.c). The loop (run.c) applies the faults. */
#ifndef EXEC_SUPERVISE_H
#define EXEC_SUPERVISE_H

#include <stddef.h>
#include <stdint.h>

#include "can/ur5e_can.h"
#include "exec_core.h"
#include "kin/ur5e_dyn.h"
#include "kin/ur_model.h"

/* One node as its heartbeats describe it. */
typedef struct {
    int64_t last_ns;     /* CLOCK_MONOTONIC of the last heartbeat [ns], 0 = never */
    uint8_t state;       /* UR5E_CAN_STATE_* it reported */
    uint16_t rx_rejected;/* its rejected-frame count */
} exec_node_t;

/* The node table, indexed by node id. */
#define EXEC_NODE_TABLE_SIZE (UR5E_CAN_NUM_NODES + 1)

/* A fault for exec_core_fault. */
typedef struct {
    int code;            /* EXEC_FAULT_* */
    int emcy_code;       /* UR5E_CAN_EMCY_* behind it, 0 = none */
    int node;            /* node id, 0 = the executive */
    char text[256];      /* why */
} sup_fault_t;

typedef struct {
    int lockstep;                    /* 1: paced by the feedback, 0: real time */
    int heartbeat_timeout_ms;        /* a node is lost after this without a heartbeat [ms] */
    int feedback_timeout_ms;         /* lockstep: the wait for the feedback to a SYNC [ms] */
    int64_t period_ns;               /* loop period [ns] */
    int64_t t_start_ns;              /* CLOCK_MONOTONIC when the loop started [ns] */
    int started;                     /* start-up over (RUNNING, or it timed out) */
    int sim_silent;                  /* the sim left a SYNC unanswered or sent nothing new: the hold stops waiting */
    int64_t missing_run;             /* consecutive ticks without a new feedback set [count] */
    int64_t feedback_missing_ticks;  /* ticks after start-up without a new set [count] */
    int64_t feedback_missing_run_max;/* longest run of them before a terminal state [count] */
} supervise_t;

void supervise_init(supervise_t *s, int lockstep, int heartbeat_timeout_ms, int feedback_timeout_ms,
                    int64_t period_ns, int64_t t_start_ns);

/* Lockstep: how long to wait for the feedback to the last SYNC [ms]. Before
 * start-up EXEC_LOCKSTEP_STARTUP_RETRY_MS (then the next SYNC); after a
 * terminal state the normal timeout until the sim once did not answer, then
 * one period. */
int supervise_feedback_wait_ms(const supervise_t *s, int terminal);

/* Lockstep: the wait for the feedback to SYNC sync_counter ended (timed_out:
 * no complete set). Returns 1 with *f for a FEEDBACK_TIMEOUT, else 0. */
int supervise_feedback_waited(supervise_t *s, int timed_out, uint16_t sync_counter, int terminal, sup_fault_t *f);

/* An emergency (emcy non-NULL: one arrived since the last tick) from any
 * time; after start-up also the arm's and gripper's heartbeat age and state.
 * Returns 1 with *f for the first fault found, else 0. */
int supervise_nodes(const supervise_t *s, int64_t now_ns, const exec_node_t nodes[EXEC_NODE_TABLE_SIZE],
                    const ur5e_can_emcy_t *emcy, sup_fault_t *f);

/* Once per tick, after supervise_nodes (fresh: a new feedback set; terminal:
 * the state after the node faults). Counts the ticks without one; in real
 * time returns 1 with *f after EXEC_FEEDBACK_MAX_MISSING_TICKS of them. */
int supervise_feedback(supervise_t *s, int fresh, int terminal, sup_fault_t *f);

typedef enum { SUP_START_WAIT = 0, SUP_START_GO, SUP_START_TIMEOUT } sup_start_t;
/* Before start-up: GO when both nodes report READY and a feedback set
 * arrived; TIMEOUT (with *f, and what was missing in why) after
 * EXEC_STARTUP_TIMEOUT_S. Both end the start-up (s->started). */
/* Before start-up: the model the arm node reported (CAN_PROTOCOL.md
 * section 5; reported_code 0 = none yet) against the plan's. SUP_START_GO
 * when they agree; SUP_START_WAIT while none has arrived within
 * EXEC_STARTUP_TIMEOUT_S; SUP_START_TIMEOUT with f set (EXEC_FAULT_ARM_MODEL)
 * when they differ or none arrived in time. */
sup_start_t supervise_arm_model(const supervise_t *s, int64_t now_ns, int reported_code, const ur_model_t *plan_model,
                                sup_fault_t *f);

sup_start_t supervise_startup(supervise_t *s, int64_t now_ns, const exec_node_t nodes[EXEC_NODE_TABLE_SIZE],
                              int fb_valid, sup_fault_t *f, char *why, size_t why_len);

/* Contact detection (a protective stop): each tick the model's gravity and
 * velocity torques at the measured state go into a ring by SYNC counter;
 * each new effort sample (counter n, the previous n0) is compared with their
 * mean over the ticks (n0, n] plus the inertial torque of the window's mean
 * acceleration (velocities of ticks n0 and n), which is what the arm node's
 * mean effort over the same ticks holds (CAN_PROTOCOL.md). The held piece is
 * a payload at the TCP. The residual is judged as the TCP wrench that
 * explains it (tau = J^T w). No allocation, no I/O. */
typedef struct {
    ur5e_dyn_model_t bare;           /* arm + gripper */
    ur5e_dyn_model_t model;          /* the same with the held piece */
    double tcp_in_flange_m[3];       /* where a held piece's mass is put [m] */
    double T_flange_tcp[16];         /* the TCP in the flange frame (row-major) */
    double wrench[6];                /* last residual as a TCP force [N] and moment [N m], base frame */
    int wrench_valid;                /* 0 near a singularity */
    double dt_s;                     /* loop period [s] */
    char held;                       /* piece the model carries, 0 = none */
    double tau_gv[EXEC_CONTACT_HISTORY][UR5E_DOF];  /* model torque without inertia, by counter % N [N m] */
    double q[EXEC_CONTACT_HISTORY][UR5E_DOF];       /* measured q of that tick [rad] */
    double qd[EXEC_CONTACT_HISTORY][UR5E_DOF];      /* its velocity by difference [rad/s] */
    uint16_t ctr[EXEC_CONTACT_HISTORY];
    uint8_t valid[EXEC_CONTACT_HISTORY];
    double q_prev[UR5E_DOF];         /* measured q of the previous fresh set [rad] */
    uint16_t ctr_prev;
    int have_prev;
    uint32_t eff_seq;                /* effort samples seen */
    uint16_t eff_ctr_prev;           /* counter of the previous effort sample */
    int have_eff_prev;
    uint8_t judged[EXEC_CONTACT_HISTORY];           /* the tick was to be judged */
    int window_judged;               /* SUP_CONTACT_* of the last window (its least judged tick) */
    double over_s;                   /* time the residual has been over a bound [s] */
    double residual_n_m[UR5E_DOF];   /* last residual [N m] */
    double residual_max_n_m[UR5E_DOF];  /* largest |residual| while checked [N m] */
    double force_xy_max_n;           /* largest sideways TCP force while checked [N] */
    double force_z_max_n;            /* largest vertical one [N] */
    double moment_max_n_m;           /* largest TCP moment [N m] */
    /* By level (SUP_CONTACT_* - 1: contact zone, near the parts, free
     * motion) and part (sideways [N], vertical [N], moment [N m]): the
     * largest in one sample, and the largest the persistence sees (the
     * smaller of two consecutive ones). */
    double peak[3][3], sustained[3][3];
    double prev_part[3];             /* the last judged sample's parts */
    int prev_level;                  /* its SUP_CONTACT_*, OFF when the last sample was not judged */
    double ratio_max;                /* largest residual / bound while checked [1] */
    long samples;                    /* samples checked [count] */
    long windows_skipped;            /* samples whose window had a missing tick [count] */
    double no_effort_s;              /* loop time since start-up without any effort sample [s] */
    int detection;                   /* SUP_CONTACT_DETECTION_* */
} supervise_contact_t;

/* Whether contact detection runs (EXEC_STATUS contact_detection). */
enum { SUP_CONTACT_DETECTION_WAITING = 0, SUP_CONTACT_DETECTION_ON = 1, SUP_CONTACT_DETECTION_OFF_NO_EFFORTS = 2 };

/* How a tick is judged (supervise_contact_judged), least first: not at all
 * (grips, stopped), in a contact zone (the held piece may bear on its
 * support: the line's slow zones the plan marks, pick and place events),
 * near the parts (the rest of line segments) or in free motion (joint
 * segments). */
enum { SUP_CONTACT_OFF = 0, SUP_CONTACT_ZONE = 1, SUP_CONTACT_NEAR = 2, SUP_CONTACT_FREE = 3 };

/* Returns 0, or -1 when the inertial table could not be built. */
int supervise_contact_init(supervise_contact_t *m, const ur_model_t *arm, double dt_s);

/* Once per tick with the tick's feedback, the piece in the hand (0 = none)
 * and how this tick is judged (SUP_CONTACT_*, supervise_contact_judged); a
 * sample is judged as the least judged tick of its window. Returns 1 with
 * *f for a CONTACT fault. */
int supervise_contact(supervise_contact_t *m, const exec_feedback_t *fb, char held_piece, int judge, sup_fault_t *f);

/* Once per tick after supervise_contact (started: the start-up is over).
 * Returns 1 once, when EXEC_CONTACT_NO_EFFORT_S passed after start-up
 * without an effort sample: detection is off (SUP_CONTACT_DETECTION_OFF_*),
 * the caller says so. */
int supervise_contact_efforts(supervise_contact_t *m, int started);

/* SUP_CONTACT_* for the core's present tick: OFF unless RUNNING or PAUSED,
 * and in grip segments (closing on a piece on the table squeezes it against
 * the table's friction until both pads bear: measured up to 9 N m at the
 * shoulder, the grasp, not a collision); FREE in joint segments; ZONE in a
 * line's contact zones (traj_seg_t zone_*_m, the settling at its end
 * included) and pick / place events; NEAR else. */
int supervise_contact_judged(const exec_core_t *c);

#endif
