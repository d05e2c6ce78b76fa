/* --latency-out: the loop's histograms (latency.h) and their JSON file. */
#include "latency.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rt.h"

static const char *const TICK_KIND_NAMES[TICK_KINDS] = {"joint", "line", "grip", "idle"};
static const char *const PHASE_NAMES[PHASES] = {"can_rx", "lcm_rx", "core", "can_tx", "telemetry"};
static const char *const PHASE_WHAT[PHASES] = {
    "can_io_poll: the CAN link drained (every queued frame read and decoded, the last read finds it empty)",
    "lcm_io_poll: the LCM notify pipe polled, queued EXEC_COMMANDs handled",
    "exec_core_tick: the segment's setpoint, the limit layer (no I/O)",
    "setpoints (ARM_SP_A/B/C, GRIP_SP) and SYNC written to the CAN link",
    "EXEC_STATUS (every 10 ms) and UR5E_JOINT_STATE encoded and published on LCM"};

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

void hist_add(hist_t *h, int64_t v_ns)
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
int64_t hist_pct_ns(const hist_t *h, double q)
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

void latency_init(latency_t *l)
{
    hist_init(&l->lat, l->lat_bins, LAT_HIST_BINS, LAT_HIST_BIN_NS);
    for (int k = 0; k < TICK_KINDS; k++)
        hist_init(&l->compute[k], l->compute_bins[k], COMPUTE_HIST_BINS, COMPUTE_HIST_BIN_NS);
    hist_init(&l->work, NULL, 0, 1);
    for (int p = 0; p < PHASES; p++) hist_init(&l->phase[p], l->phase_bins[p], PHASE_HIST_BINS, PHASE_HIST_BIN_NS);
    l->sleeps_interrupted = 0;
}

int latency_tick_kind(const exec_core_t *c)
{
    if (c->fsm.state != FSM_RUNNING || c->seg < 0 || c->seg >= c->plan->num_segments) return TICK_KIND_IDLE;
    switch (c->plan->segments[c->seg].kind) {
    case WPF_SEG_JOINT: return TICK_KIND_JOINT;
    case WPF_SEG_LINE: return TICK_KIND_LINE;
    case WPF_SEG_GRIP: return TICK_KIND_GRIP;
    default: return TICK_KIND_IDLE;
    }
}

int latency_out_open(latency_out_t *lo, const char *path)
{
    memset(lo, 0, sizeof *lo);
    lo->path = path;
    if (!path) return 0;
    if (atomic_file_begin(&lo->af, path, 0) != 0) {
        fprintf(stderr, "executive: --latency-out: %s\n", lo->af.msg);
        return -1;
    }
    lo->open = 1;
    return 0;
}

void latency_out_discard(latency_out_t *lo)
{
    if (!lo->open) return;
    atomic_file_abort(&lo->af);
    lo->open = 0;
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

int latency_out_write(latency_out_t *lo, const latency_t *l, const latency_run_info_t *info)
{
    if (!lo->open) return 0;
    lo->open = 0;
    /* Built in memory (after the loop: allocating is fine), then one atomic write. */
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (!f) {
        fprintf(stderr, "executive: --latency-out %s: open_memstream: %s\n", lo->path, strerror(errno));
        atomic_file_abort(&lo->af);
        return -1;
    }
    fprintf(f, "{\n \"program\": \"executive\",\n \"plan\": ");
    json_string(f, info->plan_path);
    fprintf(f, ",\n \"scene\": ");
    json_string(f, info->scene);
    fprintf(f, ",\n");
    fprintf(f, " \"mode\": \"%s\",\n \"rate_hz\": %.17g,\n \"period_us\": %.3f,\n", info->lockstep ? "lockstep" : "realtime",
            info->rate_hz, (double)info->period_ns / 1000.0);
    fprintf(f, " \"rt_active\": %d,\n \"fifo_priority\": %d,\n", info->rt_active, info->rt_active ? RT_FIFO_PRIORITY : 0);
    if (info->cpu_latency_held) fprintf(f, " \"cpu_dma_latency_held_us\": %d,\n", RT_CPU_DMA_LATENCY_US);
    else fprintf(f, " \"cpu_dma_latency_held_us\": null,\n");
    fprintf(f, " \"final_state\": \"%s\",\n \"fault_code\": %d,\n", info->final_state, info->fault_code);
    fprintf(f, " \"ticks\": %ld,\n \"wakeups\": %lld,\n \"sleeps_interrupted\": %lld,\n \"missed_deadlines\": %lld,\n",
            (long)info->ticks, info->lockstep ? 0LL : (long long)(l->lat.n + l->sleeps_interrupted),
            (long long)l->sleeps_interrupted, (long long)info->missed_deadlines);
    fprintf(f, " \"feedback_missing_ticks\": %lld,\n", (long long)info->feedback_missing_ticks);
    if (!info->lockstep) {
        fprintf(f, " \"wake_latency_what\": \"actual minus planned wake-up time of clock_nanosleep(CLOCK_MONOTONIC, "
                   "TIMER_ABSTIME), every tick of the loop [us]\",\n \"wake_latency_us\": ");
        hist_write_json(f, &l->lat, " ");
        fprintf(f, ",\n \"feedback_wait_us\": \"not measured in real time\",\n");
    } else {
        fprintf(f, " \"wake_latency_us\": \"not measured in lockstep (the loop waits for the feedback, not the clock)\",\n");
        fprintf(f, " \"feedback_wait_what\": \"lockstep: wait for the complete feedback to the last SYNC, ticks after "
                   "start-up [us]\",\n \"feedback_wait_us\": ");
        hist_write_json(f, &l->lat, " ");
        fprintf(f, ",\n");
    }
    fprintf(f, " \"compute_what\": \"%s to the end of the send (setpoints + SYNC), by the kind of segment the tick "
               "started in (idle: not RUNNING, or a pick/place event) [us]\",\n \"compute_us\": {",
            info->lockstep ? "feedback arrival" : "wake-up");
    for (int k = 0; k < TICK_KINDS; k++) {
        fprintf(f, "%s\n  \"%s\": ", k ? "," : "", TICK_KIND_NAMES[k]);
        hist_write_json(f, &l->compute[k], "  ");
    }
    fprintf(f, "},\n \"tick_work_what\": \"%s to the end of the tick's work (send, heartbeat, recorder, LCM "
               "status and telemetry) [us]\",\n \"tick_work_us\": ", info->lockstep ? "feedback arrival" : "wake-up");
    hist_write_json(f, &l->work, " ");
    fprintf(f, ",\n \"phase_what\": {");
    for (int p = 0; p < PHASES; p++) {
        fprintf(f, "%s\n  \"%s\": ", p ? "," : "", PHASE_NAMES[p]);
        json_string(f, PHASE_WHAT[p]);
    }
    fprintf(f, "},\n \"phase_us\": {");
    for (int p = 0; p < PHASES; p++) {
        fprintf(f, "%s\n  \"%s\": ", p ? "," : "", PHASE_NAMES[p]);
        hist_write_json(f, &l->phase[p], "  ");
    }
    fprintf(f, "}\n}\n");
    int bad = ferror(f) != 0;
    if (fclose(f) != 0) bad = 1;
    if (bad) {
        fprintf(stderr, "executive: --latency-out %s: formatting failed: %s\n", lo->path, strerror(errno));
        free(buf);
        atomic_file_abort(&lo->af);
        return -1;
    }
    const int rc = atomic_file_write(&lo->af, buf, len) == 0 && atomic_file_commit(&lo->af) == 0 ? 0 : -1;
    if (rc != 0) fprintf(stderr, "executive: --latency-out: %s\n", lo->af.msg);
    free(buf);
    atomic_file_abort(&lo->af);   /* no-op after a commit */
    return rc;
}

