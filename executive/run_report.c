/* The executive's run after its loop (run.c): the flight recorder file, the
 * loop's notes, the final EXEC_STATUS and summary lines, the end-of-run check. */
#include <math.h>
#include <stdio.h>

#include "endcheck.h"
#include "run_internal.h"

/* After the loop: the flight recorder written (if a fault froze it), the
 * loop's notes printed in order, the final EXEC_STATUS and summary line. */
void run_report(run_ctx_t *c)
{
    const run_options_t *opt = c->opt;
    const char *rec_suffix = "";
    if (c->recorder_frozen) {
        if (recorder_dump(&c->recorder, opt->recorder_path, c->core.fault_text) == 0) rec_suffix = "; flight recorder: ";
        snprintf(c->fault_text, sizeof c->fault_text, "%s%s%s", c->core.fault_text, rec_suffix,
                 rec_suffix[0] ? opt->recorder_path : "");
    }
    for (int i = 0; i < c->num_notes; i++) {
        const run_note_t *n = &c->notes[i];
        if (n->fault)
            fprintf(n->stream, "executive: %s: %s%s%s\n", fsm_state_name(n->state), n->text, rec_suffix,
                    rec_suffix[0] ? opt->recorder_path : "");
        else
            fprintf(n->stream, "%s\n", n->text);
        fflush(n->stream);
    }
    if (c->notes_dropped)
        printf("executive: %d more lines from the loop not kept (at most %d)\n", c->notes_dropped, RUN_NOTES_MAX);
    run_fill_status(c);
    (void)lcm_io_publish_status(&c->lcm, &c->status);
    const exec_core_t *k = &c->core;
    printf("executive: final state %s; ticks %ld; line tracking max %.6f m / %.6f rad; joint following max %.6f rad "
           "(joint %d); wake latency min/mean/max "
           "%.1f/%.1f/%.1f us; missed deadlines %lld; feedback missing ticks %lld (longest run %lld); CAN rx %lld (rejected %lld, "
           "stale %lld, overflow %lld) tx %lld; LCM publish errors %lld\n",
           fsm_state_name(k->fsm.state), k->tick, k->tracking_pos_max_m, k->tracking_rot_max_rad, k->following_max_rad,
           k->following_max_joint + 1, c->status.wake_latency_min_us, c->status.wake_latency_mean_us,
           c->status.wake_latency_max_us, (long long)c->ts.missed_deadlines, (long long)c->sup.feedback_missing_ticks,
           (long long)c->sup.feedback_missing_run_max, (long long)c->can.rx_frames, (long long)c->can.rx_rejected,
           (long long)c->can.rx_stale, (long long)c->can.rx_overflow, (long long)c->can.tx_frames,
           (long long)c->lcm.publish_errors);
    const obs_state_t *o = &k->obs;
    if (o->enabled)
        printf("executive: observations %ld taken; picks corrected %ld, places corrected %ld, uncorrected %ld, "
               "in-hand estimates missed %ld; largest correction %.3f mm / %.3f deg (bound %.3f mm / %.3f deg)\n",
               o->received, o->picks_corrected, o->places_corrected, o->uncorrected, o->inhand_missed,
               o->max_off_m * 1e3, o->max_yaw_rad * 180.0 / M_PI, o->tol_m * 1e3, o->tol_rad * 180.0 / M_PI);
    else
        printf("executive: observations not used: the plan has no tolerance line (as planned)\n");
    const supervise_contact_t *m = &c->contact;
    printf("executive: contact detection %s; residual max J1..J6 %.3f %.3f %.3f %.3f %.3f %.3f N m (%.2f of the "
           "bound) over %ld effort samples; TCP sideways / vertical / moment, one sample and sustained:",
           m->detection == SUP_CONTACT_DETECTION_ON ? "on" : "OFF (no efforts)", m->residual_max_n_m[0],
           m->residual_max_n_m[1], m->residual_max_n_m[2], m->residual_max_n_m[3], m->residual_max_n_m[4],
           m->residual_max_n_m[5], m->ratio_max, m->samples);
    static const char *const level_name[3] = {"zone", "near", "free"};
    for (int l = 0; l < 3; l++)
        printf(" %s %.2f %.2f %.3f / %.2f %.2f %.3f%s", level_name[l], m->peak[l][0], m->peak[l][1], m->peak[l][2],
               m->sustained[l][0], m->sustained[l][1], m->sustained[l][2], l < 2 ? "," : " [N, N, N m]\n");
    fflush(stdout);
}

/* After a DONE: the structure against the camera's (or the sim's) view of
 * it. Returns the run's exit status (EXEC_EXIT_DONE or _NOT_AS_PLANNED). */
int run_end_check(run_ctx_t *c)
{
    if (c->core.fsm.state != FSM_DONE || c->opt->verify == RUN_VERIFY_OFF) return EXEC_EXIT_DONE;
    if (c->opt->no_lcm) {
        if (c->opt->verify == RUN_VERIFY_AUTO) return EXEC_EXIT_DONE;
        printf("executive: --verify require needs LCM (not --no-lcm): assembly not verified\n");
        return EXEC_EXIT_NOT_AS_PLANNED;
    }
    char text[sizeof c->fault_text];   /* the EXEC_STATUS fault text's size: the line fits both */
    const endcheck_result_t r = endcheck_run(&c->lcm, &c->plan, c->done_us, text, sizeof text);
    const int fail = r == ENDCHECK_FAILED || (r == ENDCHECK_UNOBSERVED && c->opt->verify == RUN_VERIFY_REQUIRE);
    fprintf(fail ? stderr : stdout, "executive: %s%s\n", fail ? "FAILED: " : "", text);
    fflush(fail ? stderr : stdout);
    if (fail) {   /* the final EXEC_STATUS says it too: DONE, with the reason as its fault text */
        snprintf(c->fault_text, sizeof c->fault_text, "%s", text);
        run_fill_status(c);
        (void)lcm_io_publish_status(&c->lcm, &c->status);
    }
    return fail ? EXEC_EXIT_NOT_AS_PLANNED : EXEC_EXIT_DONE;
}
