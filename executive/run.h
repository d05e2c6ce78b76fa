/* The executive's fixed-rate loop over SocketCAN and LCM. */
#ifndef EXEC_RUN_H
#define EXEC_RUN_H

#include "rt.h"
#include "wpf/wpf.h"

typedef struct {
    const char *can_ifname;        /* --can IFACE */
    const char *plan_path;         /* PLAN */
    double rate_hz;                /* --rate HZ */
    int lockstep;                  /* --lockstep */
    rt_mode_t rt_mode;             /* --realtime-priority */
    const char *lcm_url;           /* --lcm URL (NULL: LCM's default) */
    int no_lcm;                    /* --no-lcm */
    int feedback_timeout_ms;       /* --feedback-timeout-ms (lockstep) */
    const char *recorder_path;     /* --recorder PATH */
    int telemetry_every;           /* --telemetry-every N: joint state every N ticks */
    int heartbeat_timeout_ms;      /* --heartbeat-timeout-ms: a node is lost after this [ms] */
    double speed_scale;            /* --speed-scale F, 0 < F <= 1 (exec_core_init_scaled) [1] */
} run_options_t;

/* Exit statuses of the executive. */
#define EXEC_EXIT_DONE      0   /* every segment finished */
#define EXEC_EXIT_FAULT     1   /* a fault stopped the plan, or set-up failed */
#define EXEC_EXIT_BAD_INPUT 2   /* bad plan or usage */
#define EXEC_EXIT_ESTOP     3   /* e-stop */

/* --check: load and validate the whole plan (as before a run), print a
 * one-line summary. Returns EXEC_EXIT_DONE or EXEC_EXIT_BAD_INPUT. */
int check_executive(const char *path, double rate_hz);

/* Load the plan, connect, run it. Returns an EXEC_EXIT_* status. */
int run_executive(const run_options_t *opt);

#endif
