/* SocketCAN side of the executive: one CAN link (msgs/can/can_link), the
 * protocol of msgs/CAN_PROTOCOL.md through the msgs/can codec, feedback
 * assembly by SYNC counter, heartbeats and emergencies of the other nodes.
 * Every syscall is checked and reported with its context; storage is fixed. */
#ifndef EXEC_CAN_IO_H
#define EXEC_CAN_IO_H

#include <net/if.h>
#include <stdint.h>

#include "can/ur5e_can.h"
#include "exec_core.h"
#include "supervise.h"

#define CAN_IO_RCVBUF_BYTES (1 << 20)   /* receive buffer: vcan has no flow control */
#define CAN_IO_MAX_FRAMES_PER_POLL 256  /* frames drained per call at most (bounded work) */

/* Feedback frames of one tick: bit per frame. */
#define CAN_IO_FB_POS_A 0x01u
#define CAN_IO_FB_POS_B 0x02u
#define CAN_IO_FB_POS_C 0x04u
#define CAN_IO_FB_GRIP  0x08u
#define CAN_IO_FB_ALL   0x0Fu

#define CAN_IO_ERROR_BYTES 256   /* one I/O failure message, e.g. "--can fd:4: recvmsg: the other end closed the link" */

typedef struct {
    int fd;                          /* CAN_RAW socket or fd: link, -1 when closed */
    char ifname[IF_NAMESIZE];        /* --can SPEC: interface name or fd:N */

    /* feedback assembly */
    uint8_t part_mask;               /* CAN_IO_FB_* frames of the set being assembled */
    uint16_t part_counter;           /* its counter */
    exec_feedback_t part;            /* the set being assembled */
    int have_complete;               /* a complete set was received */
    uint16_t complete_counter;       /* counter of the newest complete set */
    exec_feedback_t latest;          /* newest complete set (valid, fresh flags set) */
    double qd_rad_s[UR5E_DOF];       /* newest velocity frames [rad/s] */
    double effort_nm[UR5E_DOF];      /* newest complete effort sample [N m] */
    double eff_part_nm[UR5E_DOF];    /* the sample being assembled, triple by triple [N m] */
    uint16_t eff_part_counter;       /* counter of the effort triple(s) being assembled */
    uint8_t eff_part_mask;           /* triples of it received (bit per triple) */
    uint16_t effort_counter;         /* counter of the newest complete effort sample */
    uint32_t effort_seq;             /* complete effort samples [count] */

    exec_node_t nodes[EXEC_NODE_TABLE_SIZE];       /* from the heartbeats, indexed by node id (supervise.h) */

    int emcy_pending;                /* an emergency with a nonzero code arrived */
    int arm_model_code;              /* the model the arm node reported (ur_model_t code), 0 = none yet */
    ur5e_can_emcy_t emcy;            /* the first such emergency */

    /* counters */
    int64_t rx_frames;               /* frames received [count] */
    int64_t rx_rejected;             /* rejected by the codec or wrong size [count] */
    int64_t rx_stale;                /* feedback frames with an old counter (dropped) [count] */
    int64_t rx_overflow;             /* frames the kernel dropped (SO_RXQ_OVFL) [count] */
    int64_t tx_frames;               /* frames sent [count] */
    char first_error[CAN_IO_ERROR_BYTES];  /* the first I/O failure's message, "" when none: the fault names it */
} can_io_t;

/* Open the link `--can ifname` names: a CAN_RAW socket bound to the
 * interface, or an inherited fd:N link (msgs/can/can_link.h, shared with the
 * sim and tools/canfault). Returns 0 or -1 (reported). */
int can_io_open(can_io_t *io, const char *ifname);
void can_io_close(can_io_t *io);

/* Receive and process frames for up to timeout_ms (0: only what is queued).
 * Returns the number of frames processed, or -1 on a socket error (reported). */
int can_io_poll(can_io_t *io, int timeout_ms);

/* Lockstep: wait until the complete feedback set with this counter arrived or
 * timeout_ms passed. Returns 0 (arrived), 1 (timeout), -1 (socket error). */
int can_io_wait_feedback(can_io_t *io, uint16_t counter, int timeout_ms);

/* Copy the newest complete feedback into fb (fresh set only once per set). */
void can_io_take_feedback(can_io_t *io, exec_feedback_t *fb);

/* Senders. Each returns 0 or -1 (encoding refused or write failed; reported). */
int can_io_send_setpoint(can_io_t *io, const exec_setpoint_t *sp, uint16_t counter);
int can_io_send_sync(can_io_t *io, uint16_t counter);
int can_io_send_nmt(can_io_t *io, uint8_t command, uint8_t node_id);
int can_io_send_heartbeat(can_io_t *io, uint8_t state, uint8_t seq, uint16_t rx_rejected);
int can_io_send_emcy(can_io_t *io, uint16_t code, uint8_t state, uint16_t counter, uint16_t detail);

/* Monotonic clock [ns]. */
int64_t can_io_now_ns(void);

#endif
