#include "endcheck.h"

#include <stdio.h>

#include "exec_limits.h"

endcheck_result_t endcheck_run(lcm_io_t *io, const wpf_plan_t *plan, int64_t end_us, char *text, size_t n)
{
    static verify_goals_t goals;
    if (verify_goals_from_plan(plan, &goals) != 0) {
        snprintf(text, n, "the plan moves more than %d pieces: not verified", VERIFY_MAX_PIECES);
        return ENDCHECK_FAILED;
    }
    if (lcm_io_arm_observations(io, end_us) != 0) {
        snprintf(text, n, "cannot subscribe to %s: assembly not verified", LCM_CHANNEL_PIECE_OBSERVATIONS);
        return ENDCHECK_FAILED;
    }
    const int64_t settle_us = (int64_t)(EXEC_VERIFY_SETTLE_S * 1e6), quiet_us = (int64_t)(EXEC_VERIFY_QUIET_S * 1e6);
    const int64_t deadline_us = end_us + (int64_t)(EXEC_VERIFY_WAIT_S * 1e6);
    int64_t taken = io->obs_taken, last_new_us = lcm_io_wall_us();
    for (int64_t now = last_new_us; now < deadline_us; now = lcm_io_wall_us()) {
        if (lcm_io_wait(io, 20) != 0) break;
        if (io->obs_taken != taken) {
            taken = io->obs_taken;
            last_new_us = lcm_io_wall_us();
            if (io->obs.utime >= end_us + settle_us) break;   /* a camera: settled, take it */
        } else if (taken > 0 && lcm_io_wall_us() - last_new_us >= quiet_us) {
            break;   /* the publisher stopped (the sim after its settling): the last one */
        }
    }
    if (taken == 0) {
        snprintf(text, n, "no observation on %s within %g s of the end: assembly not verified",
                 LCM_CHANNEL_PIECE_OBSERVATIONS, EXEC_VERIFY_WAIT_S);
        return ENDCHECK_UNOBSERVED;
    }
    static verify_result_t r;
    char what[VERIFY_TEXT_BYTES];
    verify_check(&goals, &io->obs, EXEC_VERIFY_POS_M, EXEC_VERIFY_ROT_RAD, &r);
    snprintf(text, n, "assembly %s: %s (observation %.3f s after the end)", r.ok ? "verified" : "NOT as planned",
             verify_describe(&goals, &r, what, sizeof what), (double)(io->obs.utime - end_us) * 1e-6);
    return r.ok ? ENDCHECK_VERIFIED : ENDCHECK_FAILED;
}
