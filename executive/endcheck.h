/* After the loop of a run that ended DONE: is the structure the plan built
 * where the plan says? The goals (verify.c) against PIECE_OBSERVATIONS, the
 * camera's contract (msgs/LCM_CHANNELS.md), with the bounds of
 * exec_limits.h. Not real-time: the arm is at rest and the loop is over. */
#ifndef EXECUTIVE_ENDCHECK_H
#define EXECUTIVE_ENDCHECK_H

#include <stddef.h>

#include "lcm_io.h"
#include "wpf/wpf.h"

typedef enum {
    ENDCHECK_VERIFIED = 0,    /* every piece within the bounds */
    ENDCHECK_FAILED = 1,      /* a piece off its goal, or not observed */
    ENDCHECK_UNOBSERVED = 2   /* no observation arrived (no camera, no sim on LCM) */
} endcheck_result_t;

/* Waits for the observation (EXEC_VERIFY_*: the first one EXEC_VERIFY_SETTLE_S
 * after the end, else the last before the channel went quiet, at most
 * EXEC_VERIFY_WAIT_S) and judges it; text gets one line saying what was
 * found. end_us: the wall time the plan ended [us since the epoch]. */
endcheck_result_t endcheck_run(lcm_io_t *io, const wpf_plan_t *plan, int64_t end_us, char *text, size_t n);

#endif
