/* The executive's limits and tunables: named constants with units, one place.
 * The joint limits come from common/kin/ur5e_kin.h; how the bounds were sized
 * is in executive/README.md ("Limits and how they were sized"). */
#ifndef EXEC_LIMITS_H
#define EXEC_LIMITS_H

#include "kin/ur5e_kin.h"
#include "traj/traj_tunables.h"

/* Loop rate. */
#define EXEC_RATE_DEFAULT_HZ   500.0     /* [Hz] */
#define EXEC_RATE_MIN_HZ       50.0      /* [Hz] */
#define EXEC_RATE_MAX_HZ       1000.0    /* [Hz] */

/* Planned motion uses this fraction of the joint limits; the limit layer checks the full ones [1]. */
#define EXEC_PLAN_LIMIT_FRACTION TC_PLAN_LIMIT_FRACTION   /* common/traj/traj_tunables.h */
/* Relative tolerance of the limit layer's velocity / acceleration checks (double-precision setpoints) [1]. */
#define EXEC_LIMIT_CHECK_REL_TOL 1e-9
/* ... of its jerk check: third differences amplify the rounding of q by 1/dt^3 [1]. */
#define EXEC_LIMIT_JERK_REL_TOL  1e-6
/* The limit layer's jerk bound is the arm model's qddd_max_rad_s3 (the hold
 * after a fault is acceleration-limited only). */

/* Line segments: the reference's TCP acceleration and the orientation's speed / acceleration. */
#define EXEC_LINE_ACC_M_S2       0.5     /* [m/s^2] */
#define EXEC_LINE_ROT_VEL_RAD_S  0.8     /* [rad/s] */
#define EXEC_LINE_ROT_ACC_RAD_S2 2.0     /* [rad/s^2] */
/* Line end: settled when the pose error and joint speed are below these. */
#define EXEC_LINE_SETTLE_POS_M   1e-5    /* [m] */
#define EXEC_LINE_SETTLE_ROT_RAD 1e-4    /* [rad] */
#define EXEC_LINE_SETTLE_QD_RAD_S 2e-3   /* [rad/s] */
#define EXEC_LINE_SETTLE_MAX_S   1.0     /* longest settling before giving up [s] */
/* Lines: |dq/ds| s' (s'', s''') within this fraction of the planned joint limits; the rest is the curvature's [1]. */
#define EXEC_LINE_JOINT_LIMIT_FRACTION 0.7
/* Line end: the settled arm's residual velocity is braked to exact rest over this (jerk-limited) [s]. */
#define EXEC_LINE_BRAKE_S        0.08
/* Tracking-error bound on line segments (commanded reference vs measured TCP). */
#define EXEC_TRACKING_BOUND_M    1e-3    /* [m] */
#define EXEC_TRACKING_BOUND_RAD  0.02    /* [rad] */

/* Jacobian controller (damped least squares). */
#define EXEC_JC_GAIN_POS_1_S     20.0    /* position error feedback [1/s] */
#define EXEC_JC_GAIN_ROT_1_S     20.0    /* orientation error feedback [1/s] */
#define EXEC_JC_SIGMA_DAMP       0.04    /* sigma_min below which damping starts [m/rad] */
#define EXEC_JC_LAMBDA_MAX       0.04    /* largest damping [m/rad] */
#define EXEC_JC_SIGMA_SINGULAR   UR5E_SIGMA_SINGULAR_M    /* sigma_min below which a target is singular (common/kin) [m/rad] */
#define EXEC_LINE_SIGMA_ACCEPT   UR5E_SIGMA_LINE_ACCEPT_M /* a plan line below this sigma_min anywhere is refused at load [m/rad] */
/* Load-time check of a line segment: IK samples along the line. */
#define EXEC_LINE_CHECK_SAMPLES  64      /* [count] */
#define EXEC_LINE_CHECK_MAX_STEP_RAD 0.2 /* largest joint change between samples [rad] */

/* Predicted robot time (--check): a grip takes |dw| / this + EXEC_GRIP_PREDICT_SETTLE_S (the sim's fingers). */
#define EXEC_GRIP_PREDICT_M_S    0.05    /* [m/s] */
#define EXEC_GRIP_PREDICT_SETTLE_S 0.1   /* [s] */

/* Pause / resume: the trajectory's time rate ramps over the shortest multiple of this that keeps the limits. */
#define EXEC_PAUSE_RAMP_STEP_S   0.05    /* [s] */
#define EXEC_PAUSE_RAMP_STEPS    400     /* [count] */

/* Gripper. */
#define EXEC_GRIP_FORCE_N        20.0    /* commanded force limit [N] */
#define EXEC_GRIP_TIMEOUT_S      5.0     /* a grip segment longer than this is a fault [s] */

/* Start-up. */
#define EXEC_HOME_TOL_RAD        0.01    /* the arm must be at the plan's home within this [rad] */
#define EXEC_STARTUP_TIMEOUT_S   10.0    /* heartbeats + first feedback [s] */

/* Feedback. */
#define EXEC_FEEDBACK_MAX_MISSING_TICKS 50   /* real time: more ticks without a new set are a fault [ticks] */
/* Lockstep: the wait for the feedback to a SYNC, generous for an emulated VM (README) [ms]. */
#define EXEC_LOCKSTEP_TIMEOUT_MS_DEFAULT 5000
/* Lockstep start-up: a SYNC not answered within this is followed by the next [ms]. */
#define EXEC_LOCKSTEP_STARTUP_RETRY_MS 500
/* Heartbeat timeouts: UR5E_CAN_HEARTBEAT_TIMEOUT_MS (real time) and
 * UR5E_CAN_LOCKSTEP_HEARTBEAT_TIMEOUT_MS (lockstep), both in msgs/can/ur5e_can.h. */

/* |setpoint answered - measured| of every joint while moving: over it TRACKING_ERROR (README) [rad]. */
#define EXEC_FOLLOWING_BOUND_RAD 0.03
/* Setpoints kept by SYNC counter for that check, a power of two above the missing-feedback limit [ticks]. */
#define EXEC_SENT_HISTORY 64

/* Hold to rest after FAULT / ESTOP (README "Each tick"). */
#define EXEC_REST_QD_RAD_S       0.01     /* measured joint speed counted as rest [rad/s] */
#define EXEC_REST_CONFIRM_SETS   5        /* fresh feedback sets at rest before the hold ends [count] */
#define EXEC_HOLD_MAX_TICKS      1000     /* the hold gives up after this; covers the longest ramp (README) [ticks] */

/* Lockstep default of --telemetry-every: UR5E_JOINT_STATE at this rate of loop time (LCM_CHANNELS.md floor) [Hz]. */
#define EXEC_LOCKSTEP_TELEMETRY_MIN_HZ 100.0

/* Contact detection, like a protective stop (supervise_contact, README
 * "Contact detection"): the external torque residual = measured effort -
 * the model's (common/kin/ur5e_dyn: gravity, inertia, the held piece), as
 * the TCP wrench that explains it, over a bound in consecutive effort
 * samples spanning EXEC_CONTACT_PERSIST_S is a CONTACT fault. Sized on the
 * clean replays (README). */
/* Near the parts (line segments outside their contact zones: approach,
 * descent, lift; clean replays: 0.58 N / 0.62 N / 0.18 N m, README). */
#define EXEC_CONTACT_FORCE_XY_N         1.5    /* sideways TCP force [N] */
#define EXEC_CONTACT_FORCE_Z_N          5.0    /* vertical TCP force [N] */
#define EXEC_CONTACT_MOMENT_N_M         1.0    /* TCP moment [N m] */
/* In free motion (joint segments: transfers). */
#define EXEC_CONTACT_FREE_FORCE_XY_N    5.0    /* over the model error of fast transfers (README) [N] */
#define EXEC_CONTACT_FREE_FORCE_Z_N     1.5    /* [N] */
#define EXEC_CONTACT_FREE_MOMENT_N_M    2.0    /* [N m] */
/* In a contact zone (a line's slow first / last TC_CONTACT_ZONE_M where the
 * plan marks a contact, and the pick / place events): the held piece bears
 * on its support. The arm's position servo and the table are both stiff, so
 * a set-down to the exact resting height presses until the piece slips in
 * the pads (0.5 um of interference is 40 N): measured 35.5 N, 0.89 of the
 * grip's friction hold, proportional to the pad friction (README). That
 * vertical force and its moment about the TCP are the planned contact. */
#define EXEC_CONTACT_ZONE_PAD_MU        1.0    /* pad friction assumed for the hold (the sim's 1.0) [1] */
#define EXEC_CONTACT_ZONE_MARGIN        1.25   /* over the hold [1] */
#define EXEC_CONTACT_ZONE_FORCE_Z_N \
    (EXEC_CONTACT_ZONE_MARGIN * 2.0 * EXEC_GRIP_FORCE_N * EXEC_CONTACT_ZONE_PAD_MU)   /* two pads: 50 N [N] */
/* The press's moment about the TCP per newton: a force under the piece
 * reaches 0.09 m at most (a cell corner 2.5 x 1.5 cells of 30 mm from the
 * grasp), but clean set-downs measured up to 0.21 m (formation 1 seed 10,
 * T; README "Contact detection": not explained). */
#define EXEC_CONTACT_ZONE_LEVER_M       0.25   /* [m] */
#define EXEC_CONTACT_ZONE_MOMENT_N_M    2.0    /* TCP moment without a press [N m] */
/* Pressed, the piece turns a little in the pads and its foot drags on the
 * support: a sideways force of part of the press (over EXEC_CONTACT_FORCE_XY_N). */
#define EXEC_CONTACT_ZONE_DRAG_RATIO    0.25   /* [1] */
#define EXEC_CONTACT_DLS_LAMBDA         0.05   /* damping of the torque-to-wrench solve [m/rad] */
/* Joint by joint when that solve fails (not finite). */
#define EXEC_CONTACT_RESIDUAL_BASE_N_M  15.0   /* joints 1-3 (base, shoulder, elbow) [N m] */
#define EXEC_CONTACT_RESIDUAL_WRIST_N_M 3.0    /* joints 4-6 (wrists) [N m] */
#define EXEC_CONTACT_PERSIST_S          0.07   /* over a bound at least this long [s] */
#define EXEC_CONTACT_IMMEDIATE_RATIO     3.0    /* ... or this many times over it in one sample [1] */
/* An arm node that sends no effort samples (ARM_FB_EFF) this long after
 * start-up (25 Hz: 12 periods) has none: contact detection is off, said on
 * stderr and in EXEC_STATUS, not a fault. [s] */
#define EXEC_CONTACT_NO_EFFORT_S        0.5
/* Per-tick model torques kept by SYNC counter: a power of two above the
 * longest effort window (40 ms at 1 kHz = 40 ticks) [ticks]. */
#define EXEC_CONTACT_HISTORY            64

#define EXEC_STATUS_PERIOD_S     0.01     /* EXEC_STATUS at least this often [s] */

/* End-of-run check against PIECE_OBSERVATIONS (endcheck.c). */
/* Observations in the loop (observe.h). */
#define EXEC_OBS_MEAN_MAX        32       /* observations averaged while a piece stays put [count] */
#define EXEC_OBS_MOVED_M         3e-3     /* a jump this large restarts the mean: the piece moved (6 sigma of a 0.5 mm camera) [m] */
#define EXEC_OBS_MOVED_RAD       (3.0 * 3.14159265358979323846 / 180.0)  /* ... or turned [rad] */
#define EXEC_OBS_INHAND_SAMPLES  8        /* fresh observations of a held piece before the in-hand estimate [count] */
#define EXEC_OBS_DEADBAND_SIGMAS 2.0      /* an offset within this many sigmas of its mean is not corrected [1] */
#define EXEC_OBS_INHAND_WAIT_S   0.5      /* the arm waits at most this long for them after a pick [s] */
#define EXEC_OBS_CHECK_SAMPLES   EXEC_LINE_CHECK_SAMPLES  /* IK samples along a corrected line, in the tick it starts (as at load: the same step bound) [count] */
#define EXEC_OBS_WALK_PER_TICK   2        /* of them per tick (about 10-20 us), the arm holding at the line's start [count] */
#define EXEC_OBS_PRIME_WAIT_S    0.3      /* real time: waited for the first observation before the loop [s] */

#define EXEC_VERIFY_POS_M        2e-3     /* a piece farther than this from its goal fails the run [m] */
#define EXEC_VERIFY_ROT_RAD      (2.0 * 3.14159265358979323846 / 180.0)  /* ... or turned more than this [rad] */
#define EXEC_VERIFY_SETTLE_S     0.3      /* an observation this long after the end is taken at once [s] */
#define EXEC_VERIFY_QUIET_S      0.5      /* else the last one, once the channel was quiet this long [s] */
#define EXEC_VERIFY_WAIT_S       3.0      /* at most this long after the end [s] */

#endif
