/* UR5e HIL CAN protocol codec: the one source of truth for the frame layout,
 * used by the executive (C) and the sim (C++). Spec: msgs/CAN_PROTOCOL.md;
 * DBC: msgs/ur5e_hil.dbc (tests keep the three in agreement).
 *
 * Classic CAN 2.0A (11-bit IDs, DLC <= 8), 1 Mbit/s, all multi-byte signals
 * little-endian (Intel), signed values two's complement.
 * Nodes: executive (master, node 1), arm (node 2), gripper (node 3).
 *
 * Rules of the codec:
 *  - no allocation, no global state, C11; includable from C++;
 *  - encoders reject NaN/Inf (UR5E_CAN_ERR_NOT_FINITE) and values outside the
 *    signal's range (UR5E_CAN_ERR_RANGE) and then leave *frame untouched;
 *    values are rounded to the nearest step of the scale;
 *  - decoders reject extended/RTR/error frames (UR5E_CAN_ERR_FRAME_TYPE),
 *    IDs not in this protocol (UR5E_CAN_ERR_UNKNOWN_ID), a DLC other than the
 *    frame's fixed DLC (UR5E_CAN_ERR_DLC) and undefined enum values
 *    (UR5E_CAN_ERR_VALUE); the caller counts rejections and ignores the frame.
 *  - every function returns UR5E_CAN_OK (0) or a negative ur5e_can_status_t.
 */
#ifndef UR5E_CAN_H
#define UR5E_CAN_H

#include <stdint.h>
#include <linux/can.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---- Nodes ------------------------------------------------------------ */
#define UR5E_CAN_NODE_ALL        0u   /* NMT broadcast target */
#define UR5E_CAN_NODE_EXECUTIVE  1u   /* bus master: SYNC, setpoints */
#define UR5E_CAN_NODE_ARM        2u   /* the six joint servos */
#define UR5E_CAN_NODE_GRIPPER    3u   /* the two-DOF gripper */
#define UR5E_CAN_NUM_NODES       3u

#define UR5E_CAN_NUM_JOINTS      6u
#define UR5E_CAN_JOINT_PAIRS     3u   /* position frames carry 2 joints */
#define UR5E_CAN_JOINT_TRIPLES   2u   /* velocity/effort frames carry 3 joints */

/* ---- Frame IDs (11-bit; lower ID = higher priority) ------------------- */
#define UR5E_CAN_ID_NMT            0x000u /* exec -> all, event, DLC 2 */
#define UR5E_CAN_ID_SYNC           0x080u /* exec -> all, every tick, DLC 2 */
#define UR5E_CAN_ID_EMCY_BASE      0x080u /* + node id: 0x081..0x083, event, DLC 8 */
#define UR5E_CAN_ID_EMCY_EXECUTIVE 0x081u
#define UR5E_CAN_ID_EMCY_ARM       0x082u
#define UR5E_CAN_ID_EMCY_GRIPPER   0x083u
#define UR5E_CAN_ID_ARM_FB_POS_A   0x181u /* arm -> exec, every tick, J1 J2, DLC 8 */
#define UR5E_CAN_ID_ARM_FB_POS_B   0x182u /* J3 J4 */
#define UR5E_CAN_ID_ARM_FB_POS_C   0x183u /* J5 J6 */
#define UR5E_CAN_ID_ARM_FB_VEL_A   0x184u /* arm -> exec, 25 Hz, J1..J3, DLC 8 */
#define UR5E_CAN_ID_ARM_FB_VEL_B   0x185u /* J4..J6 */
#define UR5E_CAN_ID_ARM_FB_EFF_A   0x186u /* arm -> exec, 25 Hz, J1..J3, DLC 8 */
#define UR5E_CAN_ID_ARM_FB_EFF_B   0x187u /* J4..J6 */
#define UR5E_CAN_ID_GRIP_FB        0x191u /* gripper -> exec, every tick, DLC 8 */
#define UR5E_CAN_ID_ARM_SP_A       0x201u /* exec -> arm, every tick, J1 J2, DLC 8 */
#define UR5E_CAN_ID_ARM_SP_B       0x202u /* J3 J4 */
#define UR5E_CAN_ID_ARM_SP_C       0x203u /* J5 J6 */
#define UR5E_CAN_ID_GRIP_SP        0x211u /* exec -> gripper, every tick, DLC 7 */
#define UR5E_CAN_ID_HEARTBEAT_BASE 0x700u /* + node id: 0x701..0x703, 10 Hz, DLC 4 */
#define UR5E_CAN_ID_HB_EXECUTIVE   0x701u
#define UR5E_CAN_ID_HB_ARM         0x702u
#define UR5E_CAN_ID_HB_GRIPPER     0x703u

/* ---- Fixed DLCs --------------------------------------------------------- */
#define UR5E_CAN_DLC_NMT        2u
#define UR5E_CAN_DLC_SYNC       2u
#define UR5E_CAN_DLC_EMCY       8u
#define UR5E_CAN_DLC_JOINT_POS  8u   /* ARM_SP_x and ARM_FB_POS_x */
#define UR5E_CAN_DLC_JOINT_VEL  8u
#define UR5E_CAN_DLC_JOINT_EFF  8u
#define UR5E_CAN_DLC_GRIP_SP    7u
#define UR5E_CAN_DLC_GRIP_FB    8u
#define UR5E_CAN_DLC_HEARTBEAT  4u

/* ---- Scales (physical = raw * scale) and raw ranges --------------------- */
/* Joint position: int24, 1e-6 rad, +-8.388607 rad (covers the +-2 pi limits). */
#define UR5E_CAN_POS_SCALE_RAD     1e-6
#define UR5E_CAN_POS_RAW_MAX       8388607L
#define UR5E_CAN_POS_RAW_MIN       (-8388608L)
/* Joint velocity: int16, 2e-4 rad/s, +-6.5534 rad/s (2x the pi rad/s limit). */
#define UR5E_CAN_VEL_SCALE_RAD_S   2e-4
/* Joint effort: int16, 0.01 N m, +-327.67 N m (over the 150 N m servo limit). */
#define UR5E_CAN_EFF_SCALE_NM      0.01
/* Gripper opening width: uint16, 1e-5 m, 0 .. 0.65535 m. */
#define UR5E_CAN_GRIP_WIDTH_SCALE_M 1e-5
/* Gripper pad rotation: int16, 1e-4 rad, +-3.2767 rad (covers +-pi/2). */
#define UR5E_CAN_GRIP_ROT_SCALE_RAD 1e-4
/* Gripper force (limit commanded / measured): uint8, 1 N, 0 .. 255 N. */
#define UR5E_CAN_GRIP_FORCE_SCALE_N 1.0

/* Velocity and effort frames are sent at this rate, not every tick. */
#define UR5E_CAN_AUX_RATE_HZ       25u
#define UR5E_CAN_HEARTBEAT_RATE_HZ 10u
/* A node whose heartbeat is missing this long is lost (3 periods + margin). */
#define UR5E_CAN_HEARTBEAT_TIMEOUT_MS 350u
/* Lockstep default on both ends [ms]: an emulated VM's stalls are not losses (CAN_PROTOCOL.md). */
#define UR5E_CAN_LOCKSTEP_HEARTBEAT_TIMEOUT_MS 2000u

/* ---- Enumerations --------------------------------------------------------- */
/* NMT commands (exec -> node). */
#define UR5E_CAN_NMT_START       1u  /* node follows setpoints */
#define UR5E_CAN_NMT_HOLD        2u  /* node holds its measured position */
#define UR5E_CAN_NMT_RESET_FAULT 3u  /* leave FAULT (not ESTOP) to READY */

/* Node state, sent in heartbeats and emergency frames. */
#define UR5E_CAN_STATE_BOOT        0u
#define UR5E_CAN_STATE_READY       1u  /* up, not following setpoints */
#define UR5E_CAN_STATE_OPERATIONAL 2u  /* following setpoints */
#define UR5E_CAN_STATE_HOLD        3u  /* holding position (pause, fault hold) */
#define UR5E_CAN_STATE_FAULT       4u
#define UR5E_CAN_STATE_ESTOP       5u
#define UR5E_CAN_STATE_MAX         5u

/* Gripper feedback status bits. */
#define UR5E_CAN_GRIP_STATUS_MOVING  0x01u /* fingers or pads moving */
#define UR5E_CAN_GRIP_STATUS_REACHED 0x02u /* width and rotation at setpoint */
#define UR5E_CAN_GRIP_STATUS_STALLED 0x04u /* fingers stopped on an object */
#define UR5E_CAN_GRIP_STATUS_FAULT   0x08u
#define UR5E_CAN_GRIP_STATUS_MASK    0x0Fu
/* The pads are at their rotation setpoint within this [rad] (REACHED's band).
 * STALLED says only the fingers stopped: a grip that also turns the pads ends
 * when STALLED and the measured rotation is within this (the pads turn a held
 * piece, and a transit begun mid-turn sweeps it where no plan checked). */
#define UR5E_CAN_GRIP_ROT_AT_SETPOINT_RAD 2e-3

/* Emergency error codes (CANopen-like classes). 0 = error cleared. */
#define UR5E_CAN_EMCY_NO_ERROR          0x0000u
#define UR5E_CAN_EMCY_GENERIC           0x1000u
#define UR5E_CAN_EMCY_TORQUE_LIMIT      0x2310u /* detail: joint index 0..5 */
#define UR5E_CAN_EMCY_INTERNAL          0x5000u
#define UR5E_CAN_EMCY_SOFTWARE          0x6100u
#define UR5E_CAN_EMCY_RX_OVERRUN        0x8110u /* receive queue overflow */
#define UR5E_CAN_EMCY_HEARTBEAT_LOSS    0x8130u /* detail: lost node id */
#define UR5E_CAN_EMCY_PROTOCOL          0x8200u /* too many rejected frames */
#define UR5E_CAN_EMCY_SETPOINT_TIMEOUT  0x8250u /* no setpoint/SYNC in time */
#define UR5E_CAN_EMCY_FOLLOWING_ERROR   0x8611u /* detail: joint index */
#define UR5E_CAN_EMCY_POSITION_LIMIT    0x8612u /* detail: joint index */
#define UR5E_CAN_EMCY_VELOCITY_LIMIT    0x8613u /* detail: joint index */
#define UR5E_CAN_EMCY_COLLISION         0xFF01u /* sim: unplanned contact */
#define UR5E_CAN_EMCY_ESTOP             0xFF02u /* e-stop requested */

/* ---- Status codes ------------------------------------------------------- */
typedef enum {
    UR5E_CAN_OK              = 0,
    UR5E_CAN_ERR_ARG         = -1, /* NULL pointer or index out of range */
    UR5E_CAN_ERR_FRAME_TYPE  = -2, /* extended, RTR or error frame */
    UR5E_CAN_ERR_UNKNOWN_ID  = -3, /* ID not in the protocol (or not this decoder's) */
    UR5E_CAN_ERR_DLC         = -4, /* DLC differs from the frame's fixed DLC */
    UR5E_CAN_ERR_VALUE       = -5, /* undefined enum value / reserved bits set */
    UR5E_CAN_ERR_NOT_FINITE  = -6, /* encode: NaN or Inf */
    UR5E_CAN_ERR_RANGE       = -7  /* encode: value outside the signal's range */
} ur5e_can_status_t;

const char *ur5e_can_strerror(int status);

/* ---- Messages (physical units) ---------------------------------------- */
typedef struct {
    uint8_t command;       /* UR5E_CAN_NMT_* */
    uint8_t node_id;       /* target node, UR5E_CAN_NODE_ALL for every node */
} ur5e_can_nmt_t;

typedef struct {
    uint16_t counter;      /* tick counter, +1 per SYNC, wraps at 65536 */
} ur5e_can_sync_t;

typedef struct {
    uint8_t  node_id;        /* sender, 1..3 (from the ID) */
    uint16_t error_code;     /* UR5E_CAN_EMCY_* */
    uint8_t  node_state;     /* UR5E_CAN_STATE_* after the error */
    uint8_t  error_register; /* node-specific bit field, 0 = none */
    uint16_t counter;        /* last SYNC counter the node had seen */
    uint16_t detail;         /* code-specific (joint index, node id, ...) */
} ur5e_can_emcy_t;

/* Two joint positions: ARM_SP_A/B/C (commanded) and ARM_FB_POS_A/B/C (measured). */
typedef struct {
    uint8_t  pair;           /* 0: J1 J2, 1: J3 J4, 2: J5 J6 (from the ID) */
    double   pos_rad[2];     /* joint positions [rad], +-8.388607, step 1e-6 */
    uint16_t counter;        /* setpoint: the SYNC it precedes; feedback: the SYNC it answers */
} ur5e_can_joint_pos_t;

/* Three joint velocities: ARM_FB_VEL_A/B. */
typedef struct {
    uint8_t  triple;         /* 0: J1..J3, 1: J4..J6 (from the ID) */
    double   vel_rad_s[3];   /* measured joint velocities [rad/s], +-6.5534, step 2e-4 */
    uint16_t counter;        /* SYNC counter of the sample */
} ur5e_can_joint_vel_t;

/* Three joint efforts: ARM_FB_EFF_A/B. */
typedef struct {
    uint8_t  triple;         /* 0: J1..J3, 1: J4..J6 (from the ID) */
    double   effort_nm[3];   /* measured joint torques [N m], +-327.67, step 0.01 */
    uint16_t counter;        /* SYNC counter of the sample */
} ur5e_can_joint_eff_t;

typedef struct {
    double   width_m;        /* commanded opening [m], 0 .. 0.65535, step 1e-5 */
    double   rotation_rad;   /* commanded pad rotation [rad], +-3.2767, step 1e-4 */
    double   force_max_n;    /* grip force limit [N], 0 .. 255, step 1 */
    uint16_t counter;        /* the SYNC it precedes */
} ur5e_can_grip_sp_t;

typedef struct {
    double   width_m;        /* measured opening [m] */
    double   rotation_rad;   /* measured pad rotation [rad] */
    double   force_n;        /* measured grip force [N], 0 .. 255 */
    uint8_t  status;         /* UR5E_CAN_GRIP_STATUS_* bits */
    uint16_t counter;        /* the SYNC it answers */
} ur5e_can_grip_fb_t;

typedef struct {
    uint8_t  node_id;        /* sender, 1..3 (from the ID) */
    uint8_t  state;          /* UR5E_CAN_STATE_* */
    uint8_t  seq;            /* +1 per heartbeat, wraps */
    uint16_t rx_rejected;    /* frames the node rejected so far, saturating */
} ur5e_can_heartbeat_t;

typedef enum {
    UR5E_CAN_MSG_NMT = 1,
    UR5E_CAN_MSG_SYNC,
    UR5E_CAN_MSG_EMCY,
    UR5E_CAN_MSG_ARM_SP,      /* u.joint_pos */
    UR5E_CAN_MSG_ARM_FB_POS,  /* u.joint_pos */
    UR5E_CAN_MSG_ARM_FB_VEL,  /* u.joint_vel */
    UR5E_CAN_MSG_ARM_FB_EFF,  /* u.joint_eff */
    UR5E_CAN_MSG_GRIP_SP,
    UR5E_CAN_MSG_GRIP_FB,
    UR5E_CAN_MSG_HEARTBEAT
} ur5e_can_msg_kind_t;

typedef struct {
    ur5e_can_msg_kind_t kind;
    union {
        ur5e_can_nmt_t       nmt;
        ur5e_can_sync_t      sync;
        ur5e_can_emcy_t      emcy;
        ur5e_can_joint_pos_t joint_pos;
        ur5e_can_joint_vel_t joint_vel;
        ur5e_can_joint_eff_t joint_eff;
        ur5e_can_grip_sp_t   grip_sp;
        ur5e_can_grip_fb_t   grip_fb;
        ur5e_can_heartbeat_t heartbeat;
    } u;
} ur5e_can_msg_t;

/* ---- Encoders: fill frame->can_id, can_dlc, data (unused bytes zero) ---- */
int ur5e_can_encode_nmt(const ur5e_can_nmt_t *m, struct can_frame *frame);
int ur5e_can_encode_sync(const ur5e_can_sync_t *m, struct can_frame *frame);
int ur5e_can_encode_emcy(const ur5e_can_emcy_t *m, struct can_frame *frame);
int ur5e_can_encode_arm_sp(const ur5e_can_joint_pos_t *m, struct can_frame *frame);
int ur5e_can_encode_arm_fb_pos(const ur5e_can_joint_pos_t *m, struct can_frame *frame);
int ur5e_can_encode_arm_fb_vel(const ur5e_can_joint_vel_t *m, struct can_frame *frame);
int ur5e_can_encode_arm_fb_eff(const ur5e_can_joint_eff_t *m, struct can_frame *frame);
int ur5e_can_encode_grip_sp(const ur5e_can_grip_sp_t *m, struct can_frame *frame);
int ur5e_can_encode_grip_fb(const ur5e_can_grip_fb_t *m, struct can_frame *frame);
int ur5e_can_encode_heartbeat(const ur5e_can_heartbeat_t *m, struct can_frame *frame);

/* Whole-arm helpers: all six joints into the three (or two) frames, in ID
 * order. On error no frame is written. */
int ur5e_can_encode_arm_setpoint(const double q_rad[UR5E_CAN_NUM_JOINTS], uint16_t counter,
                                 struct can_frame frames[UR5E_CAN_JOINT_PAIRS]);
int ur5e_can_encode_arm_feedback_pos(const double q_rad[UR5E_CAN_NUM_JOINTS], uint16_t counter,
                                     struct can_frame frames[UR5E_CAN_JOINT_PAIRS]);
int ur5e_can_encode_arm_feedback_vel(const double qd_rad_s[UR5E_CAN_NUM_JOINTS], uint16_t counter,
                                     struct can_frame frames[UR5E_CAN_JOINT_TRIPLES]);
int ur5e_can_encode_arm_feedback_eff(const double tau_nm[UR5E_CAN_NUM_JOINTS], uint16_t counter,
                                     struct can_frame frames[UR5E_CAN_JOINT_TRIPLES]);

/* ---- Decoders ------------------------------------------------------------- */
/* Any protocol frame into the tagged union. */
int ur5e_can_decode(const struct can_frame *frame, ur5e_can_msg_t *out);

/* One frame kind; UR5E_CAN_ERR_UNKNOWN_ID when the frame is another kind. */
int ur5e_can_decode_nmt(const struct can_frame *frame, ur5e_can_nmt_t *m);
int ur5e_can_decode_sync(const struct can_frame *frame, ur5e_can_sync_t *m);
int ur5e_can_decode_emcy(const struct can_frame *frame, ur5e_can_emcy_t *m);
int ur5e_can_decode_arm_sp(const struct can_frame *frame, ur5e_can_joint_pos_t *m);
int ur5e_can_decode_arm_fb_pos(const struct can_frame *frame, ur5e_can_joint_pos_t *m);
int ur5e_can_decode_arm_fb_vel(const struct can_frame *frame, ur5e_can_joint_vel_t *m);
int ur5e_can_decode_arm_fb_eff(const struct can_frame *frame, ur5e_can_joint_eff_t *m);
int ur5e_can_decode_grip_sp(const struct can_frame *frame, ur5e_can_grip_sp_t *m);
int ur5e_can_decode_grip_fb(const struct can_frame *frame, ur5e_can_grip_fb_t *m);
int ur5e_can_decode_heartbeat(const struct can_frame *frame, ur5e_can_heartbeat_t *m);

/* ---- Table lookups ---------------------------------------------------- */
/* Fixed DLC of a protocol ID, or -1 when the ID is not in the protocol. */
int ur5e_can_expected_dlc(canid_t id);
/* DBC message name of a protocol ID ("ARM_SP_A", ...), or NULL. */
const char *ur5e_can_frame_name(canid_t id);

/* Lockstep matching with a wrapping 16-bit counter: nonzero when b is a
 * later counter than a (within half the range). */
static inline int ur5e_can_counter_after(uint16_t b, uint16_t a)
{
    uint16_t ahead = (uint16_t)(b - a);   /* modular distance from a to b */
    return ahead != 0u && ahead < 0x8000u;
}

#ifdef __cplusplus
}
#endif
#endif /* UR5E_CAN_H */
