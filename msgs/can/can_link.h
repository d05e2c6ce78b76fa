/* The CAN link of every program (executive, sim, tools/canfault): the one
 * place that turns a `--can SPEC` into a socket and reads one frame from it.
 *
 * SPEC is either
 *  - an interface name ("vcan0"): a PF_CAN / SOCK_RAW / CAN_RAW socket bound
 *    to it, with a large receive buffer (vcan has no flow control: a full
 *    buffer drops frames silently) and, if asked, the kernel's drop counter
 *    (SO_RXQ_OVFL); no filters, default loopback (every caller hears every
 *    other socket's frames, never its own); or
 *  - "fd:N": an inherited, connected socket that keeps frame boundaries
 *    (SOCK_SEQPACKET; SOCK_DGRAM is accepted too) carrying whole CAN_MTU
 *    frames, one end of a socketpair (tools/dev/replay_local.py). A
 *    development link between exactly two programs, not a CAN bus: nothing
 *    else hears it, and its receive buffer is the creator's business.
 *
 * Rules: C11, no allocation, no global state, includable from C++. Every
 * syscall is checked; a failure leaves the text "SPEC: CALL: strerror" (or
 * "SPEC: why") in the caller's buffer, which the caller prefixes with its
 * program and option name. Nothing is printed here. */
#ifndef CAN_LINK_H
#define CAN_LINK_H

#include <stddef.h>
#include <stdint.h>
#include <linux/can.h>

#ifdef __cplusplus
extern "C" {
#endif

#define CAN_LINK_FD_PREFIX "fd:"     /* SPEC prefix of an inherited socket */
#define CAN_LINK_WHY_BYTES 256       /* enough for any message of this module */

typedef enum {
    CAN_LINK_KIND_RAW = 1,           /* CAN_RAW socket bound to an interface */
    CAN_LINK_KIND_FD = 2             /* inherited fd:N socket (point to point) */
} can_link_kind_t;

typedef struct {
    int rcvbuf_bytes;                /* CAN_RAW receive buffer to ask for [bytes]; <= 0: kernel default */
    int rxq_ovfl;                    /* nonzero: enable SO_RXQ_OVFL (drop count on every read) */
} can_link_opts_t;

typedef struct {
    int fd;                          /* the socket, -1 when not open */
    can_link_kind_t kind;            /* what SPEC named */
    int rcvbuf_bytes;                /* effective receive buffer as the kernel reports it [bytes] */
    int rcvbuf_forced;               /* 1: SO_RCVBUFFORCE took; 0: SO_RCVBUF (capped by net.core.rmem_max), or fd link */
    int rcvbuf_force_errno;          /* why SO_RCVBUFFORCE failed (EPERM without CAP_NET_ADMIN), 0 if it did not */
} can_link_t;

/* Open the link SPEC names (see the top of this file). opts may be NULL (no
 * buffer request, no drop counter). Returns 0 with *out filled, or -1 with
 * out->fd == -1, nothing left open, and the reason in why (may be NULL). */
int can_link_open(const char *spec, const can_link_opts_t *opts, can_link_t *out, char *why, size_t why_len);

/* What one non-blocking read gave. Negative: the link is unusable. */
typedef enum {
    CAN_LINK_RX_FRAME = 1,           /* a whole classic frame (exactly CAN_MTU bytes) in *frame */
    CAN_LINK_RX_NONE = 0,            /* nothing queued (EAGAIN) or interrupted (EINTR): poll again */
    CAN_LINK_RX_BAD_SIZE = 2,        /* a datagram of another size (CAN FD, truncated): skipped; count it */
    CAN_LINK_RX_RESET = 3,           /* fd link: the peer left with frames of ours unread; the kernel
                                      * says ECONNRESET once, before the frames still queued here: read on */
    CAN_LINK_RX_CLOSED = -2,         /* fd link: the peer closed it (a read of 0 bytes; CAN never gives one) */
    CAN_LINK_RX_ERROR = -1           /* recvmsg failed */
} can_link_rx_t;

/* Read one datagram from fd without blocking. *rxq_drops (may be NULL) gets
 * the kernel's running count of frames this socket dropped (SO_RXQ_OVFL)
 * whenever the read carries it, also on CAN_LINK_RX_BAD_SIZE. On CLOSED or
 * ERROR the reason "SPEC: recvmsg: ..." is left in why (may be NULL). No
 * allocation: for a real-time loop. */
can_link_rx_t can_link_recv(int fd, const char *spec, struct can_frame *frame, uint32_t *rxq_drops, char *why,
                            size_t why_len);

#ifdef __cplusplus
}
#endif

#endif
