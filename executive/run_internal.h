/* The executive run's context (run.c, run_report.c): not a public API. */
#ifndef EXEC_RUN_INTERNAL_H
#define EXEC_RUN_INTERNAL_H

#include <stdint.h>
#include <stdio.h>

#include "can_io.h"
#include "exec_core.h"
#include "latency.h"
#include "lcm_io.h"
#include "recorder.h"
#include "run.h"
#include "supervise.h"

#define RUN_NOTES_MAX 128         /* lines the loop keeps for after it [count] */
#define RUN_NOTES_FOR_COMMANDS 112 /* of them, at most this many operator commands [count] */

/* A line for after the loop. A fault's line gets the flight recorder's file
 * appended once it is written. */
typedef struct {
    FILE *stream;        /* stdout or stderr */
    int fault;           /* 1: "executive: STATE: text[; flight recorder: PATH]" */
    fsm_state_t state;   /* the state a fault left the core in */
    char text[320];      /* the line, or the fault's reason */
} run_note_t;

typedef struct {
    double lat_min_us, lat_max_us, lat_sum_us;   /* wake-up latency (real time) or feedback wait (lockstep) [us] */
    int64_t lat_n;                               /* samples [count] */
    int64_t missed_deadlines;                    /* ticks whose work ended after the next deadline [count] */
} timing_stats_t;

typedef struct {
    const run_options_t *opt;
    wpf_plan_t plan;
    traj_plan_t traj;
    exec_core_t core;
    can_io_t can;
    lcm_io_t lcm;
    recorder_t recorder;
    int recorder_frozen;             /* a fault froze it: written after the loop */
    latency_t lat;                   /* --latency-out histograms */
    latency_out_t lat_out;
    supervise_t sup;
    supervise_contact_t contact;     /* contact detection (supervise.h) */
    timing_stats_t ts;
    int rt_active;                   /* SCHED_FIFO taken (rt.h) */
    int cpu_latency_fd;              /* the PM QoS request while the loop runs (rt.h), -1 when not held */
    double dt;                       /* loop period [s] */
    int64_t period_ns;               /* loop period [ns] */
    int status_every;                /* EXEC_STATUS every this many ticks [ticks] */
    int64_t deadline_ns;             /* real time: the planned wake-up of this tick [ns] */
    int64_t last_hb_ns;              /* our last heartbeat [ns] */
    uint8_t last_hb_state;           /* node state of the last heartbeat sent (0xFF: none yet) */
    uint8_t hb_seq;                  /* heartbeat sequence number */
    uint16_t counter;                /* SYNC counter of this tick */
    int sent_sync;                   /* a SYNC went out (lockstep: there is feedback to wait for) */
    int terminal_ticks;              /* ticks in DONE / FAULT / ESTOP after start-up [count] */
    int io_failed;                   /* a CAN/LCM call failed (reported) */
    fsm_state_t last_state;          /* state of the last EXEC_STATUS */
    exec_feedback_t fb;
    exec_setpoint_t sp;
    ur5e_msgs_executive_status_t status;
    ur5e_msgs_joint_state_t jstate;
    char plan_name[64], fault_text[320];
    int64_t done_us;                 /* wall time of DONE [us since the epoch] */
    int64_t obs_seen;                /* lcm.live_count given to the core [count] */
    run_note_t notes[RUN_NOTES_MAX];
    int num_notes, notes_dropped;    /* kept / not kept (the list was full) [count] */
} run_ctx_t;

/* EXEC_STATUS from the context. */
void run_fill_status(run_ctx_t *rc);
/* After the loop: the flight recorder written (if a fault froze it), the
 * loop's notes printed in order, the final EXEC_STATUS and summary line. */
void run_report(run_ctx_t *c);
/* After a DONE: the end-of-run check; the run's exit status. */
int run_end_check(run_ctx_t *c);

#endif
