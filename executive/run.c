/* The executive's fixed-rate loop: one code path for real time (paced by
 * CLOCK_MONOTONIC with clock_nanosleep TIMER_ABSTIME) and lockstep (paced by
 * the sim's feedback to each SYNC). Each tick: feedback in, operator command,
 * node checks, exec_core_tick (advance, compute, limit layer), setpoints and
 * SYNC out, heartbeat, telemetry, flight recorder.
 * Everything is allocated before the loop starts (static storage below). */
#include "run.h"

#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "can_io.h"
#include "exec_core.h"
#include "exec_limits.h"
#include "lcm_io.h"
#include "plan_load.h"
#include "recorder.h"
#include "sig/sig_stop.h"

/* Large state in static storage: taken before the loop, never freed. */
static wpf_plan_t g_plan;
static traj_plan_t g_traj;
static exec_core_t g_core;
static can_io_t g_can;
static lcm_io_t g_lcm;
static recorder_t g_recorder;
static int g_cpu_latency_fd = -1;   /* the PM QoS request while the loop runs (rt.h), -1 when not held */


typedef struct {
    double lat_min_us, lat_max_us, lat_sum_us;   /* wake-up latency (real time) or feedback wait (lockstep) [us] */
    int64_t lat_n;                               /* samples [count] */
    int64_t missed_deadlines;                    /* ticks whose work ended after the next deadline [count] */
    int64_t feedback_missing_ticks;              /* ticks without a new feedback set [count] */
    int64_t feedback_missing_run_max;            /* longest run of them while started (real time: the fault is at EXEC_FEEDBACK_MAX_MISSING_TICKS) [count] */
} timing_stats_t;

/* ---- --latency-out: histograms of the loop (static storage, a few increments per tick) ----
 * Wake-up latency (real time): actual minus planned wake-up time of the
 * clock_nanosleep(TIMER_ABSTIME) that paces the tick. In lockstep the same
 * histogram holds the wait for the feedback to the last SYNC instead (labelled
 * so in the file). Compute time: from the wake-up (real time) or the feedback's
 * arrival (lockstep) to the end of the send (setpoints + SYNC), by the kind of
 * segment the tick started in. */
#define LAT_HIST_BIN_NS 1000LL          /* latency bin width [ns] (1 us) */
#define LAT_HIST_BINS 20000             /* 1 us bins over [0, 20 ms); later samples are counted as overflow */
#define COMPUTE_HIST_BIN_NS 100LL       /* compute-time bin width [ns] (0.1 us) */
#define COMPUTE_HIST_BINS 20000         /* 0.1 us bins over [0, 2 ms); longer ticks are counted as overflow */

enum { TICK_KIND_JOINT = 0, TICK_KIND_LINE, TICK_KIND_GRIP, TICK_KIND_IDLE, TICK_KINDS };
/* idle: not RUNNING (INIT, READY, PAUSED, the hold after DONE / FAULT / ESTOP) or on an event segment (pick, place) */
static const char *const TICK_KIND_NAMES[TICK_KINDS] = {"joint", "line", "grip", "idle"};

typedef struct {
    uint32_t *bins;      /* [count] per bin: static storage of nbins (saturates at UINT32_MAX) */
    int nbins;           /* number of bins */
    int64_t bin_ns;      /* bin width [ns] */
    int64_t n;           /* samples [count] */
    int64_t overflow;    /* samples >= nbins * bin_ns, not in any bin [count] */
    int64_t early;       /* samples < 0 (a signal ended the sleep early), counted in bin 0 [count] */
    int64_t min_ns;      /* exact smallest sample [ns] */
    int64_t max_ns;      /* exact largest sample [ns] */
    double sum_ns;       /* sum of the samples [ns] */
} hist_t;

static uint32_t g_lat_bins[LAT_HIST_BINS];                    /* wake-up latency (or feedback wait) [count] */
static uint32_t g_compute_bins[TICK_KINDS][COMPUTE_HIST_BINS]; /* compute time per segment kind [count] */
static hist_t g_lat_hist;                                     /* over g_lat_bins */
static hist_t g_compute_hist[TICK_KINDS];                     /* over g_compute_bins[k] */
static hist_t g_work_hist;                                    /* whole tick's work, wake-up to before the next wait (no bins) */

/* Where the tick's work goes (--latency-out "phase_us"): the parts of the
 * compute time and the telemetry after it, each timed on every tick. */
enum { PHASE_CAN_RX = 0, PHASE_LCM_RX, PHASE_CORE, PHASE_CAN_TX, PHASE_TELEMETRY, PHASES };
static const char *const PHASE_NAMES[PHASES] = {"can_rx", "lcm_rx", "core", "can_tx", "telemetry"};
static const char *const PHASE_WHAT[PHASES] = {
    "can_io_poll: the CAN link drained (every queued frame read and decoded, the last read finds it empty)",
    "lcm_io_poll: the LCM notify pipe polled, queued EXEC_COMMANDs handled",
    "exec_core_tick: the segment's setpoint, the limit layer (no I/O)",
    "setpoints (ARM_SP_A/B/C, GRIP_SP) and SYNC written to the CAN link",
    "EXEC_STATUS (every 10 ms) and UR5E_JOINT_STATE encoded and published on LCM"};
#define PHASE_HIST_BIN_NS 100LL         /* phase bin width [ns] (0.1 us) */
#define PHASE_HIST_BINS 5000            /* 0.1 us bins over [0, 500 us); longer ones are counted as overflow */
static uint32_t g_phase_bins[PHASES][PHASE_HIST_BINS];        /* time per phase [count] */
static hist_t g_phase_hist[PHASES];                           /* over g_phase_bins[p] */
static int64_t g_sleeps_interrupted;                          /* real time: sleeps ended by a signal or an error, not in g_lat_hist [count] */

static void hist_init(hist_t *h, uint32_t *bins, int nbins, int64_t bin_ns)
{
    memset(h, 0, sizeof *h);
    h->bins = bins;
    h->nbins = nbins;
    h->bin_ns = bin_ns;
    h->min_ns = INT64_MAX;
    h->max_ns = INT64_MIN;
    if (bins) memset(bins, 0, (size_t)nbins * sizeof bins[0]);
}

/* Constant time: a compare, a division and an increment. */
static void hist_add(hist_t *h, int64_t v_ns)
{
    h->n++;
    h->sum_ns += (double)v_ns;
    if (v_ns < h->min_ns) h->min_ns = v_ns;
    if (v_ns > h->max_ns) h->max_ns = v_ns;
    if (!h->bins) return;
    int64_t b = 0;
    if (v_ns < 0) h->early++;
    else b = v_ns / h->bin_ns;
    if (b >= h->nbins) {
        h->overflow++;
        return;
    }
    if (h->bins[b] != UINT32_MAX) h->bins[b]++;
}

/* Percentile q in [0, 1] from the bins: the lower edge of the smallest bin
 * with at least ceil(q n) samples at or below it, clamped into [min, max]
 * (where the exact value lies too); the bound when it is among the overflow. [ns] */
static int64_t hist_pct_ns(const hist_t *h, double q)
{
    if (h->n == 0) return 0;
    int64_t need = (int64_t)ceil(q * (double)h->n);
    if (need < 1) need = 1;
    int64_t acc = 0, v = (int64_t)h->nbins * h->bin_ns;
    for (int b = 0; b < h->nbins; b++) {
        acc += h->bins[b];
        if (acc >= need) {
            v = (int64_t)b * h->bin_ns;
            break;
        }
    }
    if (v < h->min_ns) v = h->min_ns;
    if (v > h->max_ns) v = h->max_ns;
    return v;
}

/* One histogram as a JSON object: exact min/mean/max, percentiles from the
 * bins, and the non-empty bins as [lower edge, count] pairs. Values in us. */
static void hist_write_json(FILE *f, const hist_t *h, const char *indent)
{
    fprintf(f, "{\"n\": %lld", (long long)h->n);
    if (h->n > 0)
        fprintf(f, ", \"min\": %.3f, \"mean\": %.3f, \"max\": %.3f", (double)h->min_ns / 1000.0,
                h->sum_ns / (double)h->n / 1000.0, (double)h->max_ns / 1000.0);
    else
        fprintf(f, ", \"min\": null, \"mean\": null, \"max\": null");
    if (!h->bins) {
        fprintf(f, "}");
        return;
    }
    if (h->n > 0)
        fprintf(f, ", \"p50\": %.3f, \"p99\": %.3f, \"p999\": %.3f", (double)hist_pct_ns(h, 0.5) / 1000.0,
                (double)hist_pct_ns(h, 0.99) / 1000.0, (double)hist_pct_ns(h, 0.999) / 1000.0);
    else
        fprintf(f, ", \"p50\": null, \"p99\": null, \"p999\": null");
    fprintf(f, ",\n%s \"bin_us\": %g, \"bound_us\": %g, \"overflow\": %lld, \"early\": %lld,\n%s \"hist\": [",
            indent, (double)h->bin_ns / 1000.0, (double)h->nbins * (double)h->bin_ns / 1000.0, (long long)h->overflow,
            (long long)h->early, indent);
    int first = 1;
    for (int b = 0; b < h->nbins; b++) {
        if (!h->bins[b]) continue;
        fprintf(f, "%s[%g, %lu]", first ? "" : ", ", (double)b * (double)h->bin_ns / 1000.0, (unsigned long)h->bins[b]);
        first = 0;
    }
    fprintf(f, "]}");
}

/* The --latency-out file: opened (as PATH.tmp) before anything moves, so that
 * a bad path is refused at start-up; written and renamed over PATH at exit. */
typedef struct {
    const char *path;     /* --latency-out PATH (NULL: none) */
    char tmp[4096];       /* PATH.tmp */
    FILE *f;              /* open on tmp */
} latency_out_t;

static int latency_out_open(latency_out_t *lo, const char *path)
{
    memset(lo, 0, sizeof *lo);
    lo->path = path;
    if (!path) return 0;
    if (snprintf(lo->tmp, sizeof lo->tmp, "%s.tmp", path) >= (int)sizeof lo->tmp) {
        fprintf(stderr, "executive: --latency-out %s: path too long (at most %zu bytes)\n", path, sizeof lo->tmp - 5);
        return -1;
    }
    lo->f = fopen(lo->tmp, "w");
    if (!lo->f) {
        fprintf(stderr, "executive: --latency-out: cannot create %s: %s\n", lo->tmp, strerror(errno));
        return -1;
    }
    return 0;
}

static void latency_out_discard(latency_out_t *lo)
{
    if (!lo->f) return;
    fclose(lo->f);
    lo->f = NULL;
    remove(lo->tmp);
}

static int tick_kind_of(const exec_core_t *c)
{
    if (c->fsm.state != FSM_RUNNING || c->seg < 0 || c->seg >= c->plan->num_segments) return TICK_KIND_IDLE;
    switch (c->plan->segments[c->seg].kind) {
    case WPF_SEG_JOINT: return TICK_KIND_JOINT;
    case WPF_SEG_LINE: return TICK_KIND_LINE;
    case WPF_SEG_GRIP: return TICK_KIND_GRIP;
    default: return TICK_KIND_IDLE;
    }
}

static int64_t wall_us(void)
{
    struct timespec ts;
    if (clock_gettime(CLOCK_REALTIME, &ts) != 0) return 0;
    return (int64_t)ts.tv_sec * 1000000LL + ts.tv_nsec / 1000;
}

static void ts_from_ns(int64_t ns, struct timespec *ts)
{
    ts->tv_sec = (time_t)(ns / 1000000000LL);
    ts->tv_nsec = (long)(ns % 1000000000LL);
}

static uint8_t node_state_of(fsm_state_t s)
{
    switch (s) {
    case FSM_INIT: return UR5E_CAN_STATE_BOOT;
    case FSM_READY:
    case FSM_DONE: return UR5E_CAN_STATE_READY;
    case FSM_RUNNING: return UR5E_CAN_STATE_OPERATIONAL;
    case FSM_PAUSED: return UR5E_CAN_STATE_HOLD;
    case FSM_FAULT: return UR5E_CAN_STATE_FAULT;
    case FSM_ESTOP: return UR5E_CAN_STATE_ESTOP;
    default: return UR5E_CAN_STATE_FAULT;
    }
}

static int8_t segment_kind_of(const exec_core_t *c)
{
    if (c->seg < 0 || c->seg >= c->plan->num_segments) return UR5E_MSGS_EXECUTIVE_STATUS_T_SEGMENT_NONE;
    switch (c->plan->segments[c->seg].kind) {
    case WPF_SEG_JOINT: return UR5E_MSGS_EXECUTIVE_STATUS_T_SEGMENT_JOINT;
    case WPF_SEG_LINE: return UR5E_MSGS_EXECUTIVE_STATUS_T_SEGMENT_LINE;
    case WPF_SEG_GRIP: return UR5E_MSGS_EXECUTIVE_STATUS_T_SEGMENT_GRIP;
    default: return UR5E_MSGS_EXECUTIVE_STATUS_T_SEGMENT_NONE;
    }
}

static void fill_status(ur5e_msgs_executive_status_t *st, const run_options_t *opt, const timing_stats_t *ts,
                        char *plan_name, char *fault_text)
{
    const exec_core_t *c = &g_core;
    st->utime = wall_us();
    st->state = (int8_t)c->fsm.state;
    st->timing_mode = opt->lockstep ? UR5E_MSGS_EXECUTIVE_STATUS_T_MODE_LOCKSTEP : UR5E_MSGS_EXECUTIVE_STATUS_T_MODE_REALTIME;
    st->plan_name = plan_name;
    st->segment_index = c->seg < c->plan->num_segments ? c->seg : c->plan->num_segments - 1;
    st->segment_count = c->plan->num_segments;
    st->segment_kind = segment_kind_of(c);
    st->segment_progress = exec_core_segment_progress(c);
    st->plan_progress = exec_core_plan_progress(c);
    st->tracking_error_pos = c->tracking_pos_m;
    st->tracking_error_rot = c->tracking_rot_rad;
    st->tracking_error_pos_max = c->tracking_pos_max_m;
    st->tracking_error_rot_max = c->tracking_rot_max_rad;
    st->period_us = (int32_t)lround(1e6 / opt->rate_hz);
    st->wake_latency_min_us = ts->lat_n ? ts->lat_min_us : 0.0;
    st->wake_latency_mean_us = ts->lat_n ? ts->lat_sum_us / (double)ts->lat_n : 0.0;
    st->wake_latency_max_us = ts->lat_n ? ts->lat_max_us : 0.0;
    st->missed_deadlines = ts->missed_deadlines;
    st->tick_count = c->tick;
    st->can_rx_frames = g_can.rx_frames;
    st->can_rx_rejected = g_can.rx_rejected;
    st->can_tx_frames = g_can.tx_frames;
    st->feedback_missing_ticks = ts->feedback_missing_ticks;
    st->fault_code = c->fault_code;
    st->fault_emcy_code = c->fault_emcy_code;
    st->fault_node = (int8_t)c->fault_node;
    st->fault_text = fault_text;
}

static void fill_joint_state(ur5e_msgs_joint_state_t *js, const exec_setpoint_t *sp, const exec_feedback_t *fb,
                             int64_t tick)
{
    js->utime = wall_us();
    js->source = UR5E_MSGS_JOINT_STATE_T_SOURCE_EXECUTIVE;
    js->tick = tick;
    for (int j = 0; j < UR5E_DOF; j++) {
        js->position_cmd[j] = sp->q_rad[j];
        js->velocity_cmd[j] = sp->qd_rad_s[j];
        js->position[j] = fb->q_rad[j];
        js->velocity[j] = fb->qd_rad_s[j];
        js->effort[j] = fb->effort_nm[j];
    }
    js->gripper_width_cmd = sp->grip_width_m;
    js->gripper_rotation_cmd = sp->grip_rotation_rad;
    js->gripper_force_max = sp->grip_force_n;
    js->gripper_width = fb->grip_width_m;
    js->gripper_rotation = fb->grip_rotation_rad;
    js->gripper_force = fb->grip_force_n;
    js->gripper_status = (int8_t)fb->grip_status;
}

/* Faults detected from the bus: emergencies, heartbeats. */
static void check_nodes(int64_t now_ns, int started, int timeout_ms)
{
    if (g_can.emcy_pending) {
        g_can.emcy_pending = 0;
        exec_core_fault(&g_core, EXEC_FAULT_NODE_EMERGENCY, g_can.emcy.error_code, g_can.emcy.node_id,
                        "emergency from %s node: code 0x%04x (detail %u, node state %u)",
                        g_can.emcy.node_id == UR5E_CAN_NODE_ARM ? "arm" : "gripper", (unsigned)g_can.emcy.error_code,
                        (unsigned)g_can.emcy.detail, (unsigned)g_can.emcy.node_state);
    }
    if (!started) return;
    const uint8_t required[2] = {UR5E_CAN_NODE_ARM, UR5E_CAN_NODE_GRIPPER};
    for (int i = 0; i < 2; i++) {
        const can_io_node_t *n = &g_can.nodes[required[i]];
        const char *name = required[i] == UR5E_CAN_NODE_ARM ? "arm" : "gripper";
        int64_t age_ms = (now_ns - n->last_ns) / 1000000LL;
        if (age_ms > (int64_t)timeout_ms)
            exec_core_fault(&g_core, EXEC_FAULT_HEARTBEAT_LOSS, 0, required[i],
                            "heartbeat of the %s node lost (none for %lld ms, limit %d ms)", name, (long long)age_ms,
                            timeout_ms);
        else if (n->state == UR5E_CAN_STATE_FAULT || n->state == UR5E_CAN_STATE_ESTOP)
            exec_core_fault(&g_core, EXEC_FAULT_NODE_EMERGENCY, 0, required[i], "%s node reports state %s", name,
                            n->state == UR5E_CAN_STATE_FAULT ? "FAULT" : "ESTOP");
    }
}

static int nodes_ready(void)
{
    const can_io_node_t *a = &g_can.nodes[UR5E_CAN_NODE_ARM], *g = &g_can.nodes[UR5E_CAN_NODE_GRIPPER];
    return a->last_ns != 0 && g->last_ns != 0 && a->state == UR5E_CAN_STATE_READY && g->state == UR5E_CAN_STATE_READY;
}

/* s as a JSON string (quotes, backslashes and control characters escaped). */
static void json_string(FILE *f, const char *s)
{
    fputc('"', f);
    for (; *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\') fprintf(f, "\\%c", c);
        else if (c < 0x20) fprintf(f, "\\u%04x", c);
        else fputc(c, f);
    }
    fputc('"', f);
}

/* Writes the --latency-out file (see run.h) and renames it over PATH.
 * Returns 0, or -1 with the reason on stderr (the temp file removed). */
static int latency_out_write(latency_out_t *lo, const run_options_t *opt, const timing_stats_t *ts, int rt_active,
                             int cpu_latency_held, int64_t period_ns)
{
    if (!lo->f) return 0;
    FILE *f = lo->f;
    lo->f = NULL;
    fprintf(f, "{\n \"program\": \"executive\",\n \"plan\": ");
    json_string(f, opt->plan_path);
    fprintf(f, ",\n \"scene\": ");
    json_string(f, g_plan.scene);
    fprintf(f, ",\n");
    fprintf(f, " \"mode\": \"%s\",\n \"rate_hz\": %.17g,\n \"period_us\": %.3f,\n", opt->lockstep ? "lockstep" : "realtime",
            opt->rate_hz, (double)period_ns / 1000.0);
    fprintf(f, " \"rt_active\": %d,\n \"fifo_priority\": %d,\n", rt_active, rt_active ? RT_FIFO_PRIORITY : 0);
    if (cpu_latency_held) fprintf(f, " \"cpu_dma_latency_held_us\": %d,\n", RT_CPU_DMA_LATENCY_US);
    else fprintf(f, " \"cpu_dma_latency_held_us\": null,\n");
    fprintf(f, " \"final_state\": \"%s\",\n \"fault_code\": %d,\n", fsm_state_name(g_core.fsm.state), g_core.fault_code);
    fprintf(f, " \"ticks\": %ld,\n \"wakeups\": %lld,\n \"sleeps_interrupted\": %lld,\n \"missed_deadlines\": %lld,\n",
            g_core.tick, opt->lockstep ? 0LL : (long long)(g_lat_hist.n + g_sleeps_interrupted),
            (long long)g_sleeps_interrupted, (long long)ts->missed_deadlines);
    fprintf(f, " \"feedback_missing_ticks\": %lld,\n", (long long)ts->feedback_missing_ticks);
    if (!opt->lockstep) {
        fprintf(f, " \"wake_latency_what\": \"actual minus planned wake-up time of clock_nanosleep(CLOCK_MONOTONIC, "
                   "TIMER_ABSTIME), every tick of the loop [us]\",\n \"wake_latency_us\": ");
        hist_write_json(f, &g_lat_hist, " ");
        fprintf(f, ",\n \"feedback_wait_us\": \"not measured in real time\",\n");
    } else {
        fprintf(f, " \"wake_latency_us\": \"not measured in lockstep (the loop waits for the feedback, not the clock)\",\n");
        fprintf(f, " \"feedback_wait_what\": \"lockstep: wait for the complete feedback to the last SYNC, ticks after "
                   "start-up [us]\",\n \"feedback_wait_us\": ");
        hist_write_json(f, &g_lat_hist, " ");
        fprintf(f, ",\n");
    }
    fprintf(f, " \"compute_what\": \"%s to the end of the send (setpoints + SYNC), by the kind of segment the tick "
               "started in (idle: not RUNNING, or a pick/place event) [us]\",\n \"compute_us\": {",
            opt->lockstep ? "feedback arrival" : "wake-up");
    for (int k = 0; k < TICK_KINDS; k++) {
        fprintf(f, "%s\n  \"%s\": ", k ? "," : "", TICK_KIND_NAMES[k]);
        hist_write_json(f, &g_compute_hist[k], "  ");
    }
    fprintf(f, "},\n \"tick_work_what\": \"%s to the end of the tick's work (send, heartbeat, recorder, LCM "
               "status and telemetry) [us]\",\n \"tick_work_us\": ", opt->lockstep ? "feedback arrival" : "wake-up");
    hist_write_json(f, &g_work_hist, " ");
    fprintf(f, ",\n \"phase_what\": {");
    for (int p = 0; p < PHASES; p++) {
        fprintf(f, "%s\n  \"%s\": ", p ? "," : "", PHASE_NAMES[p]);
        json_string(f, PHASE_WHAT[p]);
    }
    fprintf(f, "},\n \"phase_us\": {");
    for (int p = 0; p < PHASES; p++) {
        fprintf(f, "%s\n  \"%s\": ", p ? "," : "", PHASE_NAMES[p]);
        hist_write_json(f, &g_phase_hist[p], "  ");
    }
    fprintf(f, "}\n}\n");
    int bad = ferror(f) != 0;
    if (fclose(f) != 0) bad = 1;
    if (bad) {
        fprintf(stderr, "executive: --latency-out: writing %s failed: %s\n", lo->tmp, strerror(errno));
        remove(lo->tmp);
        return -1;
    }
    if (rename(lo->tmp, lo->path) != 0) {
        fprintf(stderr, "executive: --latency-out: rename %s -> %s: %s\n", lo->tmp, lo->path, strerror(errno));
        remove(lo->tmp);
        return -1;
    }
    return 0;
}

int check_executive(const char *path, double rate_hz)
{
    wpf_error_t err;
    int rc = plan_load(path, &g_plan, &err);
    if (rc == WPF_OK && exec_core_init(&g_core, &g_plan, &g_traj, 1.0 / rate_hz, &err) != 0) rc = WPF_ESYNTAX;
    if (rc != WPF_OK) {
        if (err.line > 0) fprintf(stderr, "%s:%d:%d: %s\n", path, err.line, err.col, err.msg);
        else fprintf(stderr, "%s: %s\n", path, err.msg);
        return EXEC_EXIT_BAD_INPUT;
    }
    char summary[256];
    plan_summary(&g_plan, summary, sizeof summary);
    printf("%s: valid: %s; joint motion %.3f s\n", path, summary, g_traj.total_duration_s);
    return EXEC_EXIT_DONE;
}

int run_executive(const run_options_t *opt)
{
    wpf_error_t err;
    int rc = plan_load(opt->plan_path, &g_plan, &err);
    if (rc != WPF_OK) {
        if (err.line > 0) fprintf(stderr, "%s:%d:%d: %s\n", opt->plan_path, err.line, err.col, err.msg);
        else fprintf(stderr, "%s: %s\n", opt->plan_path, err.msg);
        return EXEC_EXIT_BAD_INPUT;
    }
    const double dt = 1.0 / opt->rate_hz;
    if (exec_core_init_scaled(&g_core, &g_plan, &g_traj, dt, opt->speed_scale, &err) != 0) {
        if (err.line > 0) fprintf(stderr, "%s:%d:%d: %s\n", opt->plan_path, err.line, err.col, err.msg);
        else fprintf(stderr, "%s: %s\n", opt->plan_path, err.msg);
        return EXEC_EXIT_BAD_INPUT;
    }
    char summary[256];
    plan_summary(&g_plan, summary, sizeof summary);
    printf("executive: plan %s: %s; joint motion %.2f s\n", opt->plan_path, summary, g_traj.total_duration_s);

    static latency_out_t lat_out;
    if (latency_out_open(&lat_out, opt->latency_out_path) != 0) return EXEC_EXIT_FAULT;
    hist_init(&g_lat_hist, g_lat_bins, LAT_HIST_BINS, LAT_HIST_BIN_NS);
    for (int k = 0; k < TICK_KINDS; k++)
        hist_init(&g_compute_hist[k], g_compute_bins[k], COMPUTE_HIST_BINS, COMPUTE_HIST_BIN_NS);
    hist_init(&g_work_hist, NULL, 0, 1);
    for (int p = 0; p < PHASES; p++) hist_init(&g_phase_hist[p], g_phase_bins[p], PHASE_HIST_BINS, PHASE_HIST_BIN_NS);
    g_sleeps_interrupted = 0;
    /* SCHED_FIFO first at the helpers' priority: liblcm starts its receive
     * thread in lcm_io_open (lcm_subscribe), and that thread inherits the
     * policy and priority of this one. Then the loop's thread alone goes up
     * to RT_FIFO_PRIORITY, so that the receive thread, woken by every LCM
     * datagram, never holds up a tick (rt.h). */
    int rt_active = 0;
    if (rt_setup(opt->rt_mode, RT_HELPER_FIFO_PRIORITY, &rt_active) != 0) {
        latency_out_discard(&lat_out);
        return EXEC_EXIT_FAULT;
    }
    if (rt_hold_cpu_latency(opt->rt_mode, &g_cpu_latency_fd) != 0) {
        latency_out_discard(&lat_out);
        return EXEC_EXIT_FAULT;
    }
    if (can_io_open(&g_can, opt->can_ifname) != 0) {
        rt_release_cpu_latency(&g_cpu_latency_fd);
        latency_out_discard(&lat_out);
        return EXEC_EXIT_FAULT;
    }
    if (!opt->no_lcm && lcm_io_open(&g_lcm, opt->lcm_url) != 0) {
        can_io_close(&g_can);
        rt_release_cpu_latency(&g_cpu_latency_fd);
        latency_out_discard(&lat_out);
        return EXEC_EXIT_FAULT;
    }
    if (opt->no_lcm) memset(&g_lcm, 0, sizeof g_lcm);
    if (rt_set_priority(opt->rt_mode, RT_FIFO_PRIORITY) != 0) {
        lcm_io_close(&g_lcm);
        can_io_close(&g_can);
        rt_release_cpu_latency(&g_cpu_latency_fd);
        latency_out_discard(&lat_out);
        return EXEC_EXIT_FAULT;
    }
    recorder_init(&g_recorder);

    /* SIGPIPE ignored: a write to an fd: link whose peer has left fails with
     * EPIPE (reported, then the usual bus-loss path) instead of killing us. */
    if (sig_stop_install(SIG_STOP_IGNORE_SIGPIPE) != 0) {
        fprintf(stderr, "executive: sigaction: %s\n", strerror(errno));
        lcm_io_close(&g_lcm);
        can_io_close(&g_can);
        rt_release_cpu_latency(&g_cpu_latency_fd);
        latency_out_discard(&lat_out);
        return EXEC_EXIT_FAULT;
    }
    printf("executive: %s on %s at %.0f Hz, speed scale %g, real-time priority %s, %s %d us %s\n",
           opt->lockstep ? "lockstep" : "real time", opt->can_ifname, opt->rate_hz, opt->speed_scale,
           rt_active ? "active" : "off", RT_CPU_DMA_LATENCY_PATH, RT_CPU_DMA_LATENCY_US,
           g_cpu_latency_fd >= 0 ? "held" : "not held");
    fflush(stdout);

    char plan_name[64], fault_text[320];
    snprintf(plan_name, sizeof plan_name, "%s", g_plan.scene[0] ? g_plan.scene : opt->plan_path);
    fault_text[0] = '\0';
    ur5e_msgs_executive_status_t status;
    ur5e_msgs_joint_state_t jstate;
    memset(&status, 0, sizeof status);
    memset(&jstate, 0, sizeof jstate);
    timing_stats_t ts = {.lat_min_us = INFINITY, .lat_max_us = 0, .lat_sum_us = 0, .lat_n = 0,
                         .missed_deadlines = 0, .feedback_missing_ticks = 0, .feedback_missing_run_max = 0};

    const int64_t period_ns = (int64_t)llround(1e9 / opt->rate_hz);
    const int status_every = (int)ceil(EXEC_STATUS_PERIOD_S * opt->rate_hz - 1e-9) > 0
                                 ? (int)ceil(EXEC_STATUS_PERIOD_S * opt->rate_hz - 1e-9) : 1;
    const int64_t t_start_ns = can_io_now_ns();
    int64_t deadline_ns = t_start_ns;
    int64_t last_hb_ns = 0;
    uint8_t last_hb_state = 0xFF;   /* node state of the last heartbeat sent (0xFF: none yet) */
    uint8_t hb_seq = 0;
    uint16_t counter = 0;
    int64_t missing_run = 0;   /* consecutive ticks without a new feedback set */
    int sent_sync = 0, started = 0, terminal_ticks = 0, io_failed = 0, reported = 0;
    /* The sim left a SYNC unanswered within the feedback timeout (lockstep) or
     * sent nothing new for EXEC_FEEDBACK_MAX_MISSING_TICKS (real time): the
     * hold then stops waiting for it. */
    int sim_silent = 0;
    fsm_state_t last_state = g_core.fsm.state;
    exec_feedback_t fb;
    exec_setpoint_t sp;
    memset(&fb, 0, sizeof fb);
    memset(&sp, 0, sizeof sp);

    for (;;) {
        /* 1. Wait for the tick: the clock (real time) or the feedback to the last SYNC (lockstep). */
        if (!opt->lockstep) {
            deadline_ns += period_ns;
            struct timespec dl;
            ts_from_ns(deadline_ns, &dl);
            int s;
            while ((s = clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &dl, NULL)) == EINTR && !sig_stop_received) {
            }
            if (s != 0 && s != EINTR) {
                fprintf(stderr, "executive: clock_nanosleep: %s\n", strerror(s));
                io_failed = 1;
            }
            const int64_t woke_ns = can_io_now_ns();
            /* A sleep a signal ended early is no scheduled wake-up: counted apart,
             * in neither the histogram nor the summary line's min/mean/max. */
            if (s == 0) {
                hist_add(&g_lat_hist, woke_ns - deadline_ns);
                double lat_us = (double)(woke_ns - deadline_ns) / 1000.0;
                if (lat_us < ts.lat_min_us) ts.lat_min_us = lat_us;
                if (lat_us > ts.lat_max_us) ts.lat_max_us = lat_us;
                ts.lat_sum_us += lat_us;
                ts.lat_n++;
            } else {
                g_sleeps_interrupted++;
            }
        } else if (sent_sync) {
            int64_t t0 = can_io_now_ns();
            /* Before the nodes are up a SYNC may go unanswered: send the next one after
             * EXEC_LOCKSTEP_STARTUP_RETRY_MS, never faster (a backlog of unanswered SYNCs
             * would make the sim lag behind by as many ticks). After a terminal state the
             * sim may have left: the hold waits for it with the normal timeout until it
             * once did not answer, then only briefly. */
            int timeout_ms = !started                                   ? EXEC_LOCKSTEP_STARTUP_RETRY_MS
                             : !fsm_is_terminal(g_core.fsm.state) || !sim_silent ? opt->feedback_timeout_ms
                                                                       : (int)(period_ns / 1000000LL) + 1;
            /* Wait in slices so that our heartbeat keeps going out while the sim computes
             * (the nodes judge it by their wall clocks). */
            int w = 1;
            for (int64_t waited_ms = 0; waited_ms < timeout_ms;) {
                int slice = timeout_ms - (int)waited_ms < 20 ? timeout_ms - (int)waited_ms : 20;
                w = can_io_wait_feedback(&g_can, (uint16_t)(counter - 1), slice);
                if (w != 1) break;
                int64_t t_now = can_io_now_ns();
                if (t_now - last_hb_ns >= 1000000000LL / UR5E_CAN_HEARTBEAT_RATE_HZ) {
                    uint16_t rej = g_can.rx_rejected > 65535 ? 65535 : (uint16_t)g_can.rx_rejected;
                    last_hb_state = node_state_of(g_core.fsm.state);
                    if (can_io_send_heartbeat(&g_can, last_hb_state, hb_seq++, rej) != 0) io_failed = 1;
                    last_hb_ns = t_now;
                }
                waited_ms = (t_now - t0) / 1000000LL;
            }
            if (w < 0) io_failed = 1;
            if (w == 1 && started) sim_silent = 1;
            if (w == 1 && started && !fsm_is_terminal(g_core.fsm.state))
                exec_core_fault(&g_core, EXEC_FAULT_FEEDBACK_TIMEOUT, 0, UR5E_CAN_NODE_ARM,
                                "lockstep: no complete feedback for SYNC %u within %d ms", (unsigned)(uint16_t)(counter - 1),
                                opt->feedback_timeout_ms);
            const int64_t fb_ns = can_io_now_ns();
            double wait_us = (double)(fb_ns - t0) / 1000.0;
            if (started) {
                hist_add(&g_lat_hist, fb_ns - t0);
                if (wait_us < ts.lat_min_us) ts.lat_min_us = wait_us;
                if (wait_us > ts.lat_max_us) ts.lat_max_us = wait_us;
                ts.lat_sum_us += wait_us;
                ts.lat_n++;
            }
        }
        const int64_t now_ns = can_io_now_ns();

        /* 2. Everything queued on the bus and on LCM. */
        if (can_io_poll(&g_can, 0) < 0) io_failed = 1;
        const int64_t can_rx_end_ns = can_io_now_ns();
        hist_add(&g_phase_hist[PHASE_CAN_RX], can_rx_end_ns - now_ns);
        if (lcm_io_poll(&g_lcm) < 0) io_failed = 1;
        hist_add(&g_phase_hist[PHASE_LCM_RX], can_io_now_ns() - can_rx_end_ns);
        exec_cmd_t cmd = lcm_io_take_command(&g_lcm);
        if (sig_stop_received && !fsm_is_terminal(g_core.fsm.state))
            exec_core_fault(&g_core, EXEC_FAULT_SIGNAL, 0, 0, "stopped by signal %d", (int)sig_stop_received);
        if (io_failed && !fsm_is_terminal(g_core.fsm.state))
            exec_core_fault(&g_core, EXEC_FAULT_CAN_IO, 0, 0, "CAN/LCM I/O failed (see the message above)");

        /* 3. Feedback and node supervision. */
        can_io_take_feedback(&g_can, &fb);
        if (!fb.fresh && started) ts.feedback_missing_ticks++;
        check_nodes(now_ns, started, opt->heartbeat_timeout_ms);
        if (fb.fresh) missing_run = 0;
        else if (started) missing_run++;
        if (missing_run > ts.feedback_missing_run_max && !fsm_is_terminal(g_core.fsm.state))
            ts.feedback_missing_run_max = missing_run;
        if (!opt->lockstep && missing_run > EXEC_FEEDBACK_MAX_MISSING_TICKS) sim_silent = 1;
        if (!opt->lockstep && missing_run > EXEC_FEEDBACK_MAX_MISSING_TICKS && !fsm_is_terminal(g_core.fsm.state))
            exec_core_fault(&g_core, EXEC_FAULT_FEEDBACK_TIMEOUT, 0, UR5E_CAN_NODE_ARM,
                            "no new feedback for %lld ticks (limit %d)", (long long)missing_run,
                            EXEC_FEEDBACK_MAX_MISSING_TICKS);

        /* 4. Start-up: nodes READY and the first feedback -> READY -> RUNNING. */
        if (!started && g_core.fsm.state == FSM_INIT) {
            if (fb.valid && nodes_ready()) {
                if (exec_core_ready(&g_core, &fb) == 0 && exec_core_start(&g_core) == 0) {
                    if (can_io_send_nmt(&g_can, UR5E_CAN_NMT_START, UR5E_CAN_NODE_ALL) != 0) io_failed = 1;
                }
                started = 1;
            } else if ((now_ns - t_start_ns) > (int64_t)(EXEC_STARTUP_TIMEOUT_S * 1e9)) {
                fprintf(stderr, "executive: start-up timeout after %g s: %s%s%s\n", EXEC_STARTUP_TIMEOUT_S,
                        g_can.nodes[UR5E_CAN_NODE_ARM].last_ns ? "" : "no arm heartbeat; ",
                        g_can.nodes[UR5E_CAN_NODE_GRIPPER].last_ns ? "" : "no gripper heartbeat; ",
                        fb.valid ? "" : "no feedback");
                exec_core_fault(&g_core, EXEC_FAULT_FEEDBACK_TIMEOUT, 0, 0, "start-up timeout: nodes not ready");
                started = 1;
            }
        }

        /* 5. Compute, limit, send. */
        const int tick_kind = tick_kind_of(&g_core);
        g_core.counter = counter;
        fsm_state_t state_before = g_core.fsm.state;
        const int64_t core_start_ns = can_io_now_ns();
        int have_sp = exec_core_tick(&g_core, &fb, cmd, &sp) == 0;
        hist_add(&g_phase_hist[PHASE_CORE], can_io_now_ns() - core_start_ns);
        if (cmd != EXEC_CMD_NONE) {
            static const char *const cmd_names[] = {"none", "pause", "resume", "abort", "estop"};
            printf("executive: command %s from '%s' at tick %ld: %s -> %s\n", cmd_names[cmd], g_lcm.pending_sender,
                   g_core.tick, fsm_state_name(state_before), fsm_state_name(g_core.fsm.state));
            fflush(stdout);
        }
        if (g_core.fault_new) {
            g_core.fault_new = 0;
            int written = recorder_dump(&g_recorder, opt->recorder_path, g_core.fault_text) == 0;
            snprintf(fault_text, sizeof fault_text, "%s%s%s", g_core.fault_text,
                     written ? "; flight recorder: " : "", written ? opt->recorder_path : "");
            fprintf(stderr, "executive: %s: %s\n", fsm_state_name(g_core.fsm.state), fault_text);
            uint16_t code = g_core.fsm.state == FSM_ESTOP ? UR5E_CAN_EMCY_ESTOP : UR5E_CAN_EMCY_SOFTWARE;
            if (can_io_send_emcy(&g_can, code, node_state_of(g_core.fsm.state), counter, (uint16_t)g_core.fault_code) != 0 ||
                can_io_send_nmt(&g_can, UR5E_CAN_NMT_HOLD, UR5E_CAN_NODE_ALL) != 0)
                io_failed = 1;
        }
        const int64_t can_tx_start_ns = can_io_now_ns();
        if (have_sp && can_io_send_setpoint(&g_can, &sp, counter) != 0) io_failed = 1;
        if (can_io_send_sync(&g_can, counter) != 0) io_failed = 1;
        const int64_t sent_ns = can_io_now_ns();
        hist_add(&g_phase_hist[PHASE_CAN_TX], sent_ns - can_tx_start_ns);
        hist_add(&g_compute_hist[tick_kind], sent_ns - now_ns);
        counter++;
        sent_sync = 1;

        /* 6. Heartbeat (wall clock, 10 Hz), telemetry, recorder. */
        /* Also at once on every change of the node state, so the nodes see the
         * end of the plan (READY after OPERATIONAL) before the executive leaves. */
        if (now_ns - last_hb_ns >= 1000000000LL / UR5E_CAN_HEARTBEAT_RATE_HZ ||
            node_state_of(g_core.fsm.state) != last_hb_state) {
            uint16_t rej = g_can.rx_rejected > 65535 ? 65535 : (uint16_t)g_can.rx_rejected;
            last_hb_state = node_state_of(g_core.fsm.state);
            if (can_io_send_heartbeat(&g_can, last_hb_state, hb_seq++, rej) != 0) io_failed = 1;
            last_hb_ns = now_ns;
        }
        recorder_entry_t re = {.tick = g_core.tick,
                               .t_ns = now_ns - t_start_ns,
                               .state = (int8_t)g_core.fsm.state,
                               .segment = (int16_t)g_core.seg,
                               .fb_counter = fb.counter,
                               .fb_fresh = (uint8_t)fb.fresh,
                               .grip_status = fb.grip_status,
                               .grip_width_cmd_m = sp.grip_width_m,
                               .grip_width_m = fb.grip_width_m,
                               .tracking_pos_m = g_core.tracking_pos_m,
                               .tracking_rot_rad = g_core.tracking_rot_rad};
        memcpy(re.q_cmd_rad, sp.q_rad, sizeof re.q_cmd_rad);
        memcpy(re.qd_cmd_rad_s, sp.qd_rad_s, sizeof re.qd_cmd_rad_s);
        memcpy(re.q_meas_rad, fb.q_rad, sizeof re.q_meas_rad);
        recorder_push(&g_recorder, &re);
        const int64_t telemetry_start_ns = can_io_now_ns();
        if (g_core.fsm.state != last_state || g_core.tick % status_every == 0) {
            fill_status(&status, opt, &ts, plan_name, fault_text);
            (void)lcm_io_publish_status(&g_lcm, &status);   /* counted in publish_errors */
            last_state = g_core.fsm.state;
        }
        if (have_sp && g_core.tick % opt->telemetry_every == 0) {
            fill_joint_state(&jstate, &sp, &fb, g_core.tick);
            (void)lcm_io_publish_joint_state(&g_lcm, &jstate);
        }
        const int64_t work_end_ns = can_io_now_ns();
        hist_add(&g_phase_hist[PHASE_TELEMETRY], work_end_ns - telemetry_start_ns);
        hist_add(&g_work_hist, work_end_ns - now_ns);
        if (!opt->lockstep && work_end_ns > deadline_ns + period_ns) {
            ts.missed_deadlines++;
            /* Do not try to catch up with a burst of ticks: restart the schedule from now. */
            deadline_ns = can_io_now_ns();
        }

        /* 7. End: after DONE / FAULT / ESTOP keep holding for a while, then leave. */
        if (fsm_is_terminal(g_core.fsm.state)) {
            if (!reported) {
                reported = 1;
                if (g_core.fsm.state == FSM_DONE) {
                    printf("executive: DONE after %ld ticks (%.3f s of plan time)\n", g_core.tick,
                           (double)g_core.tick * dt);
                    fflush(stdout);
                }
            }
            /* DONE: the arm is at rest at the plan's end. FAULT/ESTOP: keep sending the
             * decelerating hold until the measured arm is at rest (bounded); a sim that
             * stopped answering cannot be held through the bus: then only until the
             * commanded hold is at zero velocity. */
            if (g_core.fsm.state == FSM_DONE) break;
            /* A FAULT / ESTOP before start-up (a signal, an emergency or an I/O
             * failure while waiting for the nodes): nothing was commanded to
             * move and there is no measured state to hold (exec_core_tick
             * sends nothing in INIT), so there is no hold to wait for. */
            if (!started) {
                printf("executive: %s before start-up: nothing to hold\n", fsm_state_name(g_core.fsm.state));
                fflush(stdout);
                break;
            }
            terminal_ticks++;
            exec_hold_state_t hold = exec_core_hold_state(&g_core);
            if (hold == EXEC_HOLD_AT_REST || hold == EXEC_HOLD_TIMEOUT ||
                (sim_silent && hold == EXEC_HOLD_SETTLING)) {
                printf("executive: hold %s after %ld hold ticks (measured speed %.4f rad/s, rest below %g rad/s)\n",
                       hold == EXEC_HOLD_AT_REST ? "at rest"
                       : hold == EXEC_HOLD_TIMEOUT ? "NOT at rest: gave up (EXEC_HOLD_MAX_TICKS)"
                                                   : "commanded at rest, the sim stopped answering",
                       g_core.hold_ticks, g_core.meas_speed_rad_s, EXEC_REST_QD_RAD_S);
                fflush(stdout);
                break;
            }
        }
        if (io_failed && terminal_ticks > 2) break;   /* the bus is gone: holding is the nodes' job now */
    }
    fill_status(&status, opt, &ts, plan_name, fault_text);
    (void)lcm_io_publish_status(&g_lcm, &status);
    printf("executive: final state %s; ticks %ld; line tracking max %.6f m / %.6f rad; joint following max %.6f rad "
           "(joint %d); wake latency min/mean/max "
           "%.1f/%.1f/%.1f us; missed deadlines %lld; feedback missing ticks %lld (longest run %lld); CAN rx %lld (rejected %lld, "
           "stale %lld, overflow %lld) tx %lld; LCM publish errors %lld\n",
           fsm_state_name(g_core.fsm.state), g_core.tick, g_core.tracking_pos_max_m, g_core.tracking_rot_max_rad,
           g_core.following_max_rad, g_core.following_max_joint + 1, status.wake_latency_min_us, status.wake_latency_mean_us, status.wake_latency_max_us,
           (long long)ts.missed_deadlines, (long long)ts.feedback_missing_ticks,
           (long long)ts.feedback_missing_run_max, (long long)g_can.rx_frames,
           (long long)g_can.rx_rejected, (long long)g_can.rx_stale, (long long)g_can.rx_overflow,
           (long long)g_can.tx_frames, (long long)g_lcm.publish_errors);
    fflush(stdout);
    lcm_io_close(&g_lcm);
    can_io_close(&g_can);
    const int cpu_latency_held = g_cpu_latency_fd >= 0;
    rt_release_cpu_latency(&g_cpu_latency_fd);
    const int lat_rc = latency_out_write(&lat_out, opt, &ts, rt_active, cpu_latency_held, period_ns);
    switch (g_core.fsm.state) {
    case FSM_DONE: return g_core.fault_code == EXEC_FAULT_NONE && lat_rc == 0 ? EXEC_EXIT_DONE : EXEC_EXIT_FAULT;
    case FSM_ESTOP: return EXEC_EXIT_ESTOP;
    default: return EXEC_EXIT_FAULT;
    }
}
