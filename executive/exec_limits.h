/* The executive's limits and tunables: named constants with units, one place.
 * The joint limits themselves come from common/kin/ur5e_kin.h. */
#ifndef EXEC_LIMITS_H
#define EXEC_LIMITS_H

#include "kin/ur5e_kin.h"

/* Loop rate. */
#define EXEC_RATE_DEFAULT_HZ   500.0
#define EXEC_RATE_MIN_HZ       50.0
#define EXEC_RATE_MAX_HZ       1000.0

/* Fraction of the joint velocity / acceleration limits that trajectories and
 * the Jacobian controller plan with; the limit layer checks the full limits,
 * so planned motion never touches them. */
#define EXEC_PLAN_LIMIT_FRACTION 0.9
/* Tolerance of the limit layer on the velocity / acceleration checks, relative:
 * the setpoints leave the executive in double precision. */
#define EXEC_LIMIT_CHECK_REL_TOL 1e-9

/* Line segments: TCP acceleration of the reference along the line, and the
 * speed / acceleration of its orientation. */
#define EXEC_LINE_ACC_M_S2       0.5     /* [m/s^2] */
#define EXEC_LINE_ROT_VEL_RAD_S  0.8     /* [rad/s] */
#define EXEC_LINE_ROT_ACC_RAD_S2 2.0     /* [rad/s^2] */
/* Line end: settled when the pose error and joint speed are below these. */
#define EXEC_LINE_SETTLE_POS_M   1e-5    /* [m] */
#define EXEC_LINE_SETTLE_ROT_RAD 1e-4    /* [rad] */
#define EXEC_LINE_SETTLE_QD_RAD_S 2e-3   /* [rad/s] */
#define EXEC_LINE_SETTLE_MAX_S   1.0     /* [s] longest settling before giving up */
/* Tracking-error bound on line segments (commanded reference vs measured TCP). */
#define EXEC_TRACKING_BOUND_M    1e-3    /* [m] */
#define EXEC_TRACKING_BOUND_RAD  0.02    /* [rad] */

/* Jacobian controller (damped least squares). */
#define EXEC_JC_GAIN_POS_1_S     20.0    /* position error feedback [1/s] */
#define EXEC_JC_GAIN_ROT_1_S     20.0    /* orientation error feedback [1/s] */
#define EXEC_JC_SIGMA_DAMP       0.04    /* sigma_min [m/rad] below which damping starts */
#define EXEC_JC_LAMBDA_MAX       0.04    /* largest damping [m/rad] */
#define EXEC_JC_SIGMA_SINGULAR   UR5E_SIGMA_SINGULAR_M    /* sigma_min [m/rad] below which a target is singular (common/kin) */
#define EXEC_LINE_SIGMA_ACCEPT   UR5E_SIGMA_LINE_ACCEPT_M /* a plan line below this sigma_min anywhere is refused at load [m/rad] */
/* Load-time check of a line segment: samples along the line (IK). */
#define EXEC_LINE_CHECK_SAMPLES  64
#define EXEC_LINE_CHECK_MAX_STEP_RAD 0.2 /* largest joint change between samples [rad] */

/* Gripper. */
#define EXEC_GRIP_FORCE_N        20.0    /* commanded force limit [N] */
#define EXEC_GRIP_TIMEOUT_S      5.0     /* a grip segment longer than this is a fault [s] */

/* Start-up: the arm must be at the plan's home within this [rad]. */
#define EXEC_HOME_TOL_RAD        0.01
#define EXEC_STARTUP_TIMEOUT_S   10.0    /* heartbeats + first feedback [s] */

/* Feedback. */
#define EXEC_FEEDBACK_MAX_MISSING_TICKS 50   /* real time: ticks without a new set -> fault */
/* lockstep: wait for the feedback to a SYNC [ms] -> fault. Generous: an emulated
 * VM on a loaded host runs the sim at a few percent of real time. */
#define EXEC_LOCKSTEP_TIMEOUT_MS_DEFAULT 5000
/* Lockstep start-up: a SYNC not answered within this is followed by the next [ms]. */
#define EXEC_LOCKSTEP_STARTUP_RETRY_MS 500
/* Heartbeat timeouts: UR5E_CAN_HEARTBEAT_TIMEOUT_MS (real time) and
 * UR5E_CAN_LOCKSTEP_HEARTBEAT_TIMEOUT_MS (lockstep), both in msgs/can/ur5e_can.h. */

/* Joint following error: |last setpoint sent - measured position| of every
 * joint, checked by the limit layer on each setpoint while moving (RUNNING,
 * PAUSED) against fresh feedback; over it the executive faults
 * TRACKING_ERROR and holds. Catches a blocked arm on joint segments, where
 * the TCP tracking check of lines does not run. Sized from replays
 * (tests/faults/README.md): lockstep over vcan the largest in passing runs is
 * 0.00017 rad (fault suite, duplicated/reordered feedback; < 1e-6 rad in the
 * one-piece HIL replay at 500 Hz with joints at up to 2.8 rad/s); real time
 * adds the feedback latency, about 1-2 ticks at 2.8 rad/s = 0.006-0.011 rad
 * at 500 Hz (estimate: not measurable under TCG), a 10 ms servo lag 0.021 rad
 * (tests/executive/test_core). The fault suite's arm blocked on a joint
 * segment reaches 0.047 rad. */
#define EXEC_FOLLOWING_BOUND_RAD 0.03     /* [rad] */
/* The measurement is compared with the setpoint that was sent with its SYNC
 * counter (the one the arm was following when it was sampled), not with the
 * last one sent: feedback that arrives k ticks late (a loaded machine, a
 * late sim) would otherwise add k ticks of motion to the error (k x 2.8 mrad
 * at 2.8 rad/s and 1 kHz) and fault an arm that follows well. The setpoints
 * of the last EXEC_SENT_HISTORY ticks are kept for that (a power of two,
 * above EXEC_FEEDBACK_MAX_MISSING_TICKS: older feedback faults anyway); a
 * counter not among them is compared with the last setpoint sent. */
#define EXEC_SENT_HISTORY 64             /* [ticks] */

/* Hold to rest after FAULT / ESTOP: the loop keeps sending hold setpoints
 * (and in lockstep SYNCs, waiting for the sim with the normal feedback
 * timeout) until the commanded hold velocity is zero and the measured joint
 * speeds (velocity frames and differences of measured positions) stayed
 * below EXEC_REST_QD_RAD_S for EXEC_REST_CONFIRM_SETS fresh feedback sets;
 * it gives up after EXEC_HOLD_MAX_TICKS (the nodes hold by themselves after
 * NMT HOLD). */
#define EXEC_REST_QD_RAD_S       0.01     /* [rad/s] */
#define EXEC_REST_CONFIRM_SETS   5        /* [count] */
/* Covers the longest ramp (2.8 rad/s at 0.9 x 8 rad/s^2: 0.39 s = 390 ticks at
 * 1 kHz) plus settling; measured: 15-23 hold ticks at 250 Hz in the fault suite. */
#define EXEC_HOLD_MAX_TICKS      1000     /* [ticks] */

/* Lockstep default of --telemetry-every: UR5E_JOINT_STATE decimated to this
 * rate of loop time, the channel's floor in msgs/LCM_CHANNELS.md [Hz]. */
#define EXEC_LOCKSTEP_TELEMETRY_MIN_HZ 100.0

/* Status publication: at least every 10 ms. */
#define EXEC_STATUS_PERIOD_S     0.01

#endif
