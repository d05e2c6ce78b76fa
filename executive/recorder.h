/* Flight recorder: a fixed ring buffer of the last RECORDER_CAPACITY ticks of
 * commands and feedback before a fault, written to a file after the loop.
 * Storage is inside the struct (no allocation); recorder_push is O(1). */
#ifndef EXEC_RECORDER_H
#define EXEC_RECORDER_H

#include <stdint.h>

#include "kin/ur5e_kin.h"

#define RECORDER_CAPACITY 1000   /* entries: one second at the largest rate (1 kHz) */

typedef struct {
    int64_t tick;                     /* tick number since start [ticks] */
    int64_t t_ns;                     /* CLOCK_MONOTONIC at the tick [ns] */
    int8_t state;                     /* fsm_state_t */
    int16_t segment;                  /* segment index, -1 before the first */
    uint16_t fb_counter;              /* counter of the feedback set used */
    uint8_t fb_fresh;                 /* 1 when that set was new this tick */
    uint8_t grip_status;              /* gripper status bits */
    double q_cmd_rad[UR5E_DOF];       /* commanded joint positions [rad] */
    double qd_cmd_rad_s[UR5E_DOF];    /* commanded joint velocities [rad/s] */
    double q_meas_rad[UR5E_DOF];      /* measured joint positions [rad] */
    double grip_width_cmd_m;          /* commanded opening [m] */
    double grip_width_m;              /* measured opening [m] */
    double tracking_pos_m;            /* line tracking error, position [m] */
    double tracking_rot_rad;          /* line tracking error, orientation [rad] */
} recorder_entry_t;

typedef struct {
    recorder_entry_t entries[RECORDER_CAPACITY];   /* ring storage */
    int head;                                      /* next slot to write */
    int count;                                     /* valid entries, <= RECORDER_CAPACITY */
} recorder_t;

void recorder_init(recorder_t *r);
void recorder_push(recorder_t *r, const recorder_entry_t *e);
/* i-th oldest entry (0 = oldest), or NULL when i >= count. */
const recorder_entry_t *recorder_get(const recorder_t *r, int i);
/* Write the entries, oldest first, as text (one line each, header first) to
 * path via a temporary file + fsync + rename, with open/write (no stdio, no
 * allocation). run.c calls it after the loop. Returns 0 or -1 (errno set;
 * message on stderr). */
int recorder_dump(const recorder_t *r, const char *path, const char *reason);

#endif
