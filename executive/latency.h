/* The loop's timing for --latency-out (run.h): histograms in static storage,
 * a few increments per tick, written as JSON at exit. */
#ifndef EXEC_LATENCY_H
#define EXEC_LATENCY_H

#include <stdint.h>
#include <stdio.h>

#include "exec_core.h"
#include "io/atomic_file.h"

#define LAT_HIST_BIN_NS 1000LL          /* latency bin width [ns] */
#define LAT_HIST_BINS 20000             /* bins of LAT_HIST_BIN_NS: [0, 20 ms), later samples are overflow [count] */
#define COMPUTE_HIST_BIN_NS 100LL       /* compute-time bin width [ns] */
#define COMPUTE_HIST_BINS 20000         /* bins of COMPUTE_HIST_BIN_NS: [0, 2 ms) [count] */
#define PHASE_HIST_BIN_NS 100LL         /* phase bin width [ns] */
#define PHASE_HIST_BINS 5000            /* bins of PHASE_HIST_BIN_NS: [0, 500 us) [count] */

/* The kind of segment a tick started in; idle: not RUNNING (INIT, READY,
 * PAUSED, the hold after DONE / FAULT / ESTOP) or an event segment (pick, place). */
enum { TICK_KIND_JOINT = 0, TICK_KIND_LINE, TICK_KIND_GRIP, TICK_KIND_IDLE, TICK_KINDS };
/* Where the tick's work goes ("phase_us"). */
enum { PHASE_CAN_RX = 0, PHASE_LCM_RX, PHASE_CORE, PHASE_CAN_TX, PHASE_TELEMETRY, PHASES };

typedef struct {
    uint32_t *bins;      /* [count] per bin, nbins of them (saturate at UINT32_MAX); NULL: no bins */
    int nbins;           /* number of bins */
    int64_t bin_ns;      /* bin width [ns] */
    int64_t n;           /* samples [count] */
    int64_t overflow;    /* samples >= nbins * bin_ns, not in any bin [count] */
    int64_t early;       /* samples < 0 (a signal ended the sleep early), counted in bin 0 [count] */
    int64_t min_ns;      /* exact smallest sample [ns] */
    int64_t max_ns;      /* exact largest sample [ns] */
    double sum_ns;       /* sum of the samples [ns] */
} hist_t;

typedef struct {
    /* Real time: wake-up latency (actual minus planned wake-up of the
     * clock_nanosleep TIMER_ABSTIME); lockstep: the wait for the feedback to
     * the last SYNC. */
    hist_t lat;
    hist_t compute[TICK_KINDS];   /* wake-up (or feedback arrival) to the end of the send, per kind */
    hist_t work;                  /* the whole tick's work (no bins) */
    hist_t phase[PHASES];         /* each part of the work */
    int64_t sleeps_interrupted;   /* real time: sleeps ended by a signal or an error, not in lat [count] */
    uint32_t lat_bins[LAT_HIST_BINS];
    uint32_t compute_bins[TICK_KINDS][COMPUTE_HIST_BINS];
    uint32_t phase_bins[PHASES][PHASE_HIST_BINS];
} latency_t;

/* Empties every histogram (before the loop). */
void latency_init(latency_t *l);
/* Constant time: a compare, a division and an increment. */
void hist_add(hist_t *h, int64_t v_ns);
/* Percentile q in [0, 1] from the bins [ns] (see latency.c). */
int64_t hist_pct_ns(const hist_t *h, double q);

/* The kind of segment the core is in (TICK_KIND_*). */
int latency_tick_kind(const exec_core_t *c);

/* The --latency-out file: its temporary file (common/io) made before
 * anything moves, so that a bad path is refused at start-up; written and
 * renamed over PATH at exit. */
typedef struct {
    const char *path;     /* --latency-out PATH (NULL: none) */
    int open;             /* 1: af holds the temporary file */
    atomic_file_t af;
} latency_out_t;

/* What the file says besides the histograms. */
typedef struct {
    const char *plan_path, *scene, *final_state;
    int lockstep, rt_active, cpu_latency_held, fault_code;
    double rate_hz;
    int64_t period_ns, ticks, missed_deadlines, feedback_missing_ticks;
} latency_run_info_t;

/* Returns 0 (also for path NULL), or -1 with the reason on stderr. */
int latency_out_open(latency_out_t *lo, const char *path);
/* Closes and removes the temp file (set-up failed before the loop). */
void latency_out_discard(latency_out_t *lo);
/* Writes the file and renames it over PATH. Returns 0 (also when none was
 * asked for), or -1 with the reason on stderr (the temp file removed). */
int latency_out_write(latency_out_t *lo, const latency_t *l, const latency_run_info_t *info);

#endif
