/* exec_bench: the executive's per-tick code without I/O (make bench, issue 5 item 2).
 *
 *   exec_bench ticks PLAN --kind joint|line|grip|other|all --count N [--rate HZ]
 *       No sleeping: N ticks of the given segment kind of exec_core_tick() (the
 *       plan replayed as often as needed) on feedback from a simulated arm
 *       (tests/executive/test_util.h: first-order servo lag, gripper that
 *       stalls on a piece). Under `valgrind --tool=callgrind
 *       --collect-atstart=no` only exec_core_tick() of ticks whose segment is
 *       of that kind is collected (CALLGRIND_TOGGLE_COLLECT), so the total
 *       Ir / N is the instruction count of one tick. Prints one JSON line with
 *       the compute time per tick (mean, p50, p99).
 *
 *   exec_bench load PLAN --count N
 *       N times the executive's load-time preparation, exec_core_init(): the
 *       parameterisation of every segment (traj_plan_time) and the IK walk
 *       that validates every line; and N times the parameterisation alone,
 *       traj_plan_time() under the executive's limits (exec_plan_limits).
 *       Prints one JSON line with min / median / max of each in ms of the
 *       thread's CPU time (issue
 *       16's target: the parameterisation in 20 ms or less per plan).
 *
 * The loop itself (wake-up latency, compute time with the CAN and LCM I/O,
 * heap calls) is measured on the real executive: build/bin/executive
 * --latency-out FILE under bench/alloc_count.so (bench.py section 2). */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <valgrind/callgrind.h>

#include "exec_core.h"
#include "exec_limits.h"
#include "plan_load.h"
#include "test_util.h"

/* ---- storage (static: nothing on the heap) --------------------------------- */
#define CPU_BINS 50000             /* compute-time histogram: 20 ns bins, 0 .. 1 ms */
#define CPU_BIN_NS 20
#define LOAD_RUNS_MAX 1000         /* load mode: samples kept for the median */
#define KINDS 4                    /* joint, line, grip, other (events, holding) */
static const char *const KIND_NAMES[KINDS] = {"joint", "line", "grip", "other"};

static wpf_plan_t g_plan;
static traj_plan_t g_traj;
static exec_core_t g_core;
static int64_t g_cpu_hist[CPU_BINS];          /* [count] per 20 ns of compute; last bin = overflow */
static int64_t g_load_ns[LOAD_RUNS_MAX];      /* [ns] one exec_core_init() each */
static int64_t g_param_ns[LOAD_RUNS_MAX];     /* [ns] one traj_plan_time() each */

static int64_t clock_ns(clockid_t id, const char *id_name)
{
    struct timespec ts;
    if (clock_gettime(id, &ts) != 0) {
        fprintf(stderr, "exec_bench: clock_gettime(%s): %s\n", id_name, strerror(errno));
        exit(1);
    }
    return (int64_t)ts.tv_sec * 1000000000LL + ts.tv_nsec;
}

static int64_t now_ns(void) { return clock_ns(CLOCK_MONOTONIC, "CLOCK_MONOTONIC"); }

/* The load mode's clock: this thread's CPU time, so that a loaded host
 * (other processes on the cores) does not count; the robot loads a plan
 * before its loop starts, on a core of its own. */
static int64_t cpu_ns(void) { return clock_ns(CLOCK_THREAD_CPUTIME_ID, "CLOCK_THREAD_CPUTIME_ID"); }

static int kind_of_current(const exec_core_t *c)
{
    if (c->seg < 0 || c->seg >= c->plan->num_segments) return 3;
    switch (c->plan->segments[c->seg].kind) {
    case WPF_SEG_JOINT: return 0;
    case WPF_SEG_LINE: return 1;
    case WPF_SEG_GRIP: return 2;
    default: return 3;
    }
}

/* A fresh replay of the plan: core re-initialised, arm at home, READY -> RUNNING. */
typedef struct {
    sim_arm_t arm;
    exec_feedback_t fb;
    uint16_t counter;
} replay_t;

static int replay_start(replay_t *r, double dt)
{
    wpf_error_t err;
    if (exec_core_init(&g_core, &g_plan, &g_traj, dt, &err) != 0) {
        fprintf(stderr, "exec_bench: exec_core_init: plan line %d: %s\n", err.line, err.msg);
        return -1;
    }
    sim_arm_init(&r->arm, g_plan.home_rad, 0.005);
    /* Something to stall on when the fingers close: a piece a little wider
     * than the narrowest grip of the plan (a pick expects a stall). */
    double w_min = 0.0;
    for (int i = 0; i < g_plan.num_segments; i++)
        if (g_plan.segments[i].kind == WPF_SEG_GRIP && (w_min == 0.0 || g_plan.segments[i].width_m < w_min))
            w_min = g_plan.segments[i].width_m;
    r->arm.piece_w_m = w_min > 0.0 ? w_min + 0.0005 : 0.0;
    memset(&r->fb, 0, sizeof r->fb);
    exec_setpoint_t hold;
    memset(&hold, 0, sizeof hold);
    memcpy(hold.q_rad, g_plan.home_rad, sizeof hold.q_rad);
    hold.grip_width_m = r->arm.width_m;
    r->counter = 0;
    sim_arm_step(&r->arm, &hold, r->counter, dt, &r->fb);
    if (exec_core_ready(&g_core, &r->fb) != 0 || exec_core_start(&g_core) != 0) {
        fprintf(stderr, "exec_bench: start refused: %s\n", g_core.fault_text);
        return -1;
    }
    return 0;
}

static int64_t pct_from_hist(const int64_t *h, int bins, int64_t total, double q)
{
    /* Smallest bin b such that at least q of the samples are <= b. */
    const int64_t need = (int64_t)ceil(q * (double)total);
    int64_t acc = 0;
    for (int b = 0; b < bins; b++) {
        acc += h[b];
        if (acc >= need && acc > 0) return b;
    }
    return bins - 1;
}

static void usage(void)
{
    fprintf(stderr,
            "usage: exec_bench ticks PLAN --kind joint|line|grip|other|all --count N [--rate HZ]\n"
            "       exec_bench load PLAN --count N\n");
}

static int parse_double(const char *what, const char *s, double lo, double hi, double *out)
{
    char *end = NULL;
    errno = 0;
    double v = strtod(s, &end);
    if (errno || end == s || *end || !(v >= lo && v <= hi)) {
        fprintf(stderr, "exec_bench: %s: '%s' is not a number in [%g, %g]\n", what, s, lo, hi);
        return -1;
    }
    *out = v;
    return 0;
}

static int run_ticks(double rate_hz, const char *kind_name, long count)
{
    int want = -1;   /* -1 = all kinds */
    for (int k = 0; k < KINDS; k++)
        if (strcmp(kind_name, KIND_NAMES[k]) == 0) want = k;
    if (want < 0 && strcmp(kind_name, "all") != 0) {
        fprintf(stderr, "exec_bench: --kind: '%s' is not joint, line, grip, other or all\n", kind_name);
        return 2;
    }
    const double dt = 1.0 / rate_hz;
    replay_t r;
    if (replay_start(&r, dt) != 0) return 1;
    long done = 0, replays = 1, total = 0;
    double sum_ns = 0;
    /* Bounded: at most 1000 replays' worth of ticks. */
    const long max_total = 1000L * 10000000L;
    while (done < count && total < max_total) {
        exec_setpoint_t sp;
        const int kind = kind_of_current(&g_core);
        const int collect = want < 0 || kind == want;
        r.counter++;
        g_core.counter = r.counter;
        const int64_t t0 = now_ns();
        if (collect) CALLGRIND_TOGGLE_COLLECT;
        const int rc = exec_core_tick(&g_core, &r.fb, EXEC_CMD_NONE, &sp);
        if (collect) CALLGRIND_TOGGLE_COLLECT;
        const int64_t t1 = now_ns();
        total++;
        if (rc != 0 || g_core.fault_code != EXEC_FAULT_NONE) {
            fprintf(stderr, "exec_bench: fault: %s\n", g_core.fault_text);
            return 1;
        }
        if (collect) {
            done++;
            sum_ns += (double)(t1 - t0);
            int64_t cb = (t1 - t0) / CPU_BIN_NS;
            g_cpu_hist[cb >= CPU_BINS ? CPU_BINS - 1 : cb]++;
        }
        sim_arm_step(&r.arm, &sp, r.counter, dt, &r.fb);
        if (g_core.fsm.state == FSM_DONE) {
            if (replay_start(&r, dt) != 0) return 1;
            replays++;
        }
    }
    printf("{\"kind\": \"%s\", \"ticks\": %ld, \"all_ticks\": %ld, \"replays\": %ld, \"mean_compute_us\": %.4f, "
           "\"p50_compute_us\": %.2f, \"p99_compute_us\": %.2f, \"on_valgrind\": %d}\n",
           kind_name, done, total, replays, done ? sum_ns / done / 1000.0 : 0.0,
           done ? pct_from_hist(g_cpu_hist, CPU_BINS, done, 0.5) * CPU_BIN_NS / 1000.0 : 0.0,
           done ? pct_from_hist(g_cpu_hist, CPU_BINS, done, 0.99) * CPU_BIN_NS / 1000.0 : 0.0,
           (int)RUNNING_ON_VALGRIND);
    return done == count ? 0 : 1;
}

static int cmp_i64(const void *a, const void *b)
{
    const int64_t x = *(const int64_t *)a, y = *(const int64_t *)b;
    return (x > y) - (x < y);
}

static int run_load(double rate_hz, long count)
{
    if (count > LOAD_RUNS_MAX) {
        fprintf(stderr, "exec_bench: load --count %ld: at most %d\n", count, LOAD_RUNS_MAX);
        return 2;
    }
    double vmax[UR5E_DOF], amax[UR5E_DOF], jmax[UR5E_DOF];
    exec_plan_limits(wpf_plan_model(&g_plan), 1.0, vmax, amax, jmax);
    for (long i = 0; i < count; i++) {
        wpf_error_t err;
        int64_t t0 = cpu_ns();
        int rc = exec_core_init(&g_core, &g_plan, &g_traj, 1.0 / rate_hz, &err);
        g_load_ns[i] = cpu_ns() - t0;
        if (rc == 0) {
            t0 = cpu_ns();
            rc = traj_plan_time(&g_plan, vmax, amax, jmax, 1.0, &g_traj, &err);
            g_param_ns[i] = cpu_ns() - t0;
        }
        if (rc != 0) {
            fprintf(stderr, "exec_bench: load: plan line %d: %s\n", err.line, err.msg);
            return 1;
        }
    }
    qsort(g_load_ns, (size_t)count, sizeof g_load_ns[0], cmp_i64);
    qsort(g_param_ns, (size_t)count, sizeof g_param_ns[0], cmp_i64);
    printf("{\"mode\": \"load\", \"clock\": \"thread cpu time\", \"runs\": %ld, \"segments\": %d, \"init_min_ms\": %.3f, "
           "\"init_median_ms\": %.3f, \"init_max_ms\": %.3f, \"param_min_ms\": %.3f, \"param_median_ms\": %.3f, "
           "\"param_max_ms\": %.3f}\n",
           count, g_plan.num_segments, g_load_ns[0] / 1e6, g_load_ns[count / 2] / 1e6, g_load_ns[count - 1] / 1e6,
           g_param_ns[0] / 1e6, g_param_ns[count / 2] / 1e6, g_param_ns[count - 1] / 1e6);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        usage();
        return 2;
    }
    const char *mode = argv[1], *plan_path = argv[2], *kind = "all";
    double rate = EXEC_RATE_DEFAULT_HZ, count = 0;
    if (strcmp(mode, "ticks") != 0 && strcmp(mode, "load") != 0) {
        fprintf(stderr, "exec_bench: unknown mode '%s' (the loop is measured on build/bin/executive --latency-out)\n",
                mode);
        usage();
        return 2;
    }
    for (int i = 3; i < argc; i++) {
        const char *a = argv[i];
        const int has = i + 1 < argc;
        if (strcmp(a, "--rate") == 0 && has) {
            if (parse_double("--rate", argv[++i], EXEC_RATE_MIN_HZ, EXEC_RATE_MAX_HZ, &rate) != 0) return 2;
        } else if (strcmp(a, "--count") == 0 && has) {
            if (parse_double("--count", argv[++i], 1, 1e9, &count) != 0) return 2;
        } else if (strcmp(a, "--kind") == 0 && has) {
            kind = argv[++i];
        } else {
            fprintf(stderr, "exec_bench: unknown or incomplete option '%s'\n", a);
            usage();
            return 2;
        }
    }
    wpf_error_t err;
    if (plan_load(plan_path, &g_plan, &err) != WPF_OK) {
        fprintf(stderr, "%s:%d:%d: %s\n", plan_path, err.line, err.col, err.msg);
        return 2;
    }
    if (count <= 0) {
        fprintf(stderr, "exec_bench: %s needs --count N\n", mode);
        return 2;
    }
    if (strcmp(mode, "load") == 0) return run_load(rate, (long)count);
    return run_ticks(rate, kind, (long)count);
}
