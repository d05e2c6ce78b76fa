/* The contact monitor (executive/supervise.c supervise_contact) driven by an
 * ideal arm made here: a smooth joint motion whose true torques are the
 * model's (common/kin/ur5e_dyn) plus J^T of an external TCP wrench, reported
 * as 40 ms window means like the arm node's EFF frames. Quiet without a
 * wrench, trips on a sustained sideways push and on a hard vertical one, not
 * on one short spike, not on a set-down's press in a contact zone (up to the
 * grip's hold, with its drag and moment), not outside judged ticks; the held
 * piece is part of the model; an arm that sends no efforts turns detection
 * off, once, without a fault. */
#include <math.h>
#include <string.h>

#include "../tap.h"
#include "exec_core.h"
#include "exec_limits.h"
#include "kin/so3.h"
#include "kin/ur5e_dyn.h"
#include "soma/soma.h"
#include "supervise.h"

#define DT_S 0.002
#define WINDOW_TICKS 20   /* 40 ms at 500 Hz */

static const double G_BASE[3] = {0, 0, -UR5E_GRAVITY_M_S2};
static const double Q0[UR5E_DOF] = {0.3, -1.4, 1.6, -1.8, -1.5708, 0.2};

/* The arm's joints at tick k: a slow swing of every joint (peak 0.3 rad/s). */
static void arm_q(long k, double q[UR5E_DOF], double qd[UR5E_DOF], double qdd[UR5E_DOF])
{
    const double t = k * DT_S, w = 1.5, amp = 0.2;
    for (int i = 0; i < UR5E_DOF; i++) {
        q[i] = Q0[i] + amp * sin(w * t + i);
        qd[i] = amp * w * cos(w * t + i);
        qdd[i] = -amp * w * w * sin(w * t + i);
    }
}

typedef struct {
    double force_n[3];      /* external force at the TCP while active [N] */
    long from, to;          /* ticks it acts [from, to) */
    char held;              /* piece in the hand (true payload) */
    char told;              /* piece the monitor is told about */
    long judge_from;        /* ticks before this are not judged */
    int level;              /* SUP_CONTACT_* of the judged ticks; 0: NEAR */
} scenario_t;

typedef struct {
    int faulted;
    long fault_tick;
    sup_fault_t f;
    supervise_contact_t m;
} outcome_t;

static void run(const scenario_t *sc, long ticks, outcome_t *o)
{
    ur5e_dyn_model_t truth;
    gripper_params_t gp;
    double T_ft[16];
    gripper_params_default(&gp);
    gripper_tcp_in_flange(&gp, T_ft);
    ur5e_dyn_model_ur5e(&truth);
    ur5e_dyn_add_gripper(&truth, &gp);
    if (sc->held) {
        const double c[3] = {T_ft[3], T_ft[7], T_ft[11]};
        ur5e_dyn_add_to_flange(&truth, soma_piece_mass_kg(soma_piece(sc->held), SOMA_CUBE_EDGE_DEFAULT_M,
                                                          SOMA_DENSITY_KG_M3), c, NULL);
    }
    memset(o, 0, sizeof *o);
    CHECK(supervise_contact_init(&o->m, &UR_MODEL_UR5E, DT_S) == 0, "init");
    exec_feedback_t fb;
    memset(&fb, 0, sizeof fb);
    double sum[UR5E_DOF] = {0};
    for (long k = 1; k <= ticks && !o->faulted; k++) {
        double q[UR5E_DOF], qd[UR5E_DOF], qdd[UR5E_DOF], tau[UR5E_DOF], J[36];
        arm_q(k, q, qd, qdd);
        ur5e_inverse_dynamics(&truth, q, qd, qdd, G_BASE, tau);
        if (k >= sc->from && k < sc->to) {
            /* the arm pushes with f: the motors add J^T f */
            ur5e_jacobian(q, T_ft, J);
            for (int i = 0; i < UR5E_DOF; i++)
                for (int a = 0; a < 3; a++) tau[i] += J[6 * a + i] * sc->force_n[a];
        }
        for (int i = 0; i < UR5E_DOF; i++) sum[i] += tau[i] / WINDOW_TICKS;
        fb.valid = fb.fresh = 1;
        fb.counter = (uint16_t)k;
        memcpy(fb.q_rad, q, sizeof q);
        if (k % WINDOW_TICKS == 0) {
            memcpy(fb.effort_nm, sum, sizeof sum);
            memset(sum, 0, sizeof sum);
            fb.effort_counter = (uint16_t)k;
            fb.effort_seq++;
        }
        const int level = sc->level ? sc->level : SUP_CONTACT_NEAR;
        if (supervise_contact(&o->m, &fb, sc->told, k >= sc->judge_from ? level : SUP_CONTACT_OFF, &o->f)) {
            o->faulted = 1;
            o->fault_tick = k;
        }
    }
}

static void test_quiet(void)
{
    tap_begin("no external wrench: no fault, residual well under its bounds");
    outcome_t o;
    const scenario_t sc = {.from = -1, .to = -1};
    run(&sc, 5000, &o);
    CHECK(!o.faulted, "faulted: %s", o.f.text);
    CHECK(o.m.samples > 200, "only %ld samples judged", o.m.samples);
    CHECK(o.m.ratio_max < 0.2, "residual reached %.3f of its bound", o.m.ratio_max);
    printf("# quiet: %ld samples, largest residual %.3f of the bound (sideways %.3f N, vertical %.3f N)\n", o.m.samples,
           o.m.ratio_max, o.m.force_xy_max_n, o.m.force_z_max_n);
    tap_end();
}

static void test_sideways_push(void)
{
    tap_begin("a sustained sideways push of twice the bound faults CONTACT within the persistence time");
    outcome_t o;
    const scenario_t sc = {.force_n = {2.0 * EXEC_CONTACT_FORCE_XY_N, 0, 0}, .from = 1000, .to = 5000};
    run(&sc, 5000, &o);
    CHECK(o.faulted, "no fault (largest residual %.3f of the bound)", o.m.ratio_max);
    CHECK(o.f.code == EXEC_FAULT_CONTACT && o.f.node == UR5E_CAN_NODE_ARM, "code %d node %d", o.f.code, o.f.node);
    CHECK(strstr(o.f.text, "contact: joint ") != NULL && strstr(o.f.text, "TCP force") != NULL, "text: %s", o.f.text);
    const double delay_s = (o.fault_tick - sc.from) * DT_S;
    CHECK(delay_s >= EXEC_CONTACT_PERSIST_S - 1e-9 && delay_s <= EXEC_CONTACT_PERSIST_S + 2 * WINDOW_TICKS * DT_S,
          "faulted %.3f s after the push began", delay_s);
    printf("# push %.1f N: fault after %.0f ms: %s\n", sc.force_n[0], delay_s * 1e3, o.f.text);
    tap_end();
}

static void test_short_spike(void)
{
    tap_begin("one 40 ms window over the bound (below the immediate ratio) is not a contact");
    outcome_t o;
    const scenario_t sc = {.force_n = {0, 0.9 * EXEC_CONTACT_IMMEDIATE_RATIO * EXEC_CONTACT_FORCE_XY_N, 0}, .from = 1001,
                           .to = 1001 + WINDOW_TICKS};
    run(&sc, 3000, &o);
    CHECK(!o.faulted, "faulted: %s", o.f.text);
    CHECK(o.m.ratio_max > 1.0, "the spike was not seen (%.3f of the bound)", o.m.ratio_max);
    tap_end();
}

static void test_hard_hit(void)
{
    tap_begin("one window far over the bound (a hard hit) faults at once");
    outcome_t o;
    const scenario_t sc = {.force_n = {0, 1.2 * EXEC_CONTACT_IMMEDIATE_RATIO * EXEC_CONTACT_FORCE_XY_N, 0},
                           .from = 1001, .to = 1001 + WINDOW_TICKS};
    run(&sc, 3000, &o);
    CHECK(o.faulted && o.f.code == EXEC_FAULT_CONTACT, "no fault (largest %.2f of the bound)", o.m.ratio_max);
    CHECK(o.fault_tick <= sc.to, "faulted at tick %ld, the hit ended at %ld", o.fault_tick, sc.to);
    tap_end();
}

static void test_vertical(void)
{
    tap_begin("near the parts a vertical push over its bound is a contact; under it is not");
    outcome_t o;
    scenario_t sc = {.force_n = {0, 0, 0.6 * EXEC_CONTACT_FORCE_Z_N}, .from = 1000, .to = 3000};
    run(&sc, 3000, &o);
    CHECK(!o.faulted, "faulted at %.1f N vertical: %s", sc.force_n[2], o.f.text);
    CHECK(fabs(o.m.force_z_max_n - sc.force_n[2]) < 0.05 * sc.force_n[2], "vertical force seen as %.2f N, applied %.2f",
          o.m.force_z_max_n, sc.force_n[2]);
    sc.force_n[2] = -1.5 * EXEC_CONTACT_FORCE_Z_N;
    run(&sc, 3000, &o);
    CHECK(o.faulted && o.f.code == EXEC_FAULT_CONTACT, "no fault at %.1f N vertical", sc.force_n[2]);
    tap_end();
}

static void test_zone_press(void)
{
    tap_begin("in a contact zone a set-down's press up to the grip's hold is the planned contact; more is not");
    outcome_t o;
    /* the support pushes up under the piece (the arm's motors see it as the arm pushing down) */
    const double press_n = 0.9 * EXEC_CONTACT_ZONE_FORCE_Z_N / EXEC_CONTACT_ZONE_MARGIN;   /* 0.9 of the hold */
    scenario_t sc = {.force_n = {0.5 * EXEC_CONTACT_ZONE_DRAG_RATIO * press_n, 0, -press_n}, .from = 1000, .to = 3000,
                     .level = SUP_CONTACT_ZONE};
    run(&sc, 3000, &o);
    CHECK(!o.faulted, "faulted at %.1f N pressed, %.1f N dragged: %s", press_n, sc.force_n[0], o.f.text);
    CHECK(fabs(o.m.force_z_max_n - press_n) < 0.05 * press_n, "press seen as %.2f N, applied %.2f", o.m.force_z_max_n,
          press_n);
    sc.level = SUP_CONTACT_NEAR;   /* the same press outside the zone */
    run(&sc, 3000, &o);
    CHECK(o.faulted && o.f.code == EXEC_FAULT_CONTACT, "near the parts, %.1f N vertical did not fault", press_n);
    sc.level = SUP_CONTACT_ZONE;
    sc.force_n[2] = -1.3 * EXEC_CONTACT_ZONE_FORCE_Z_N;
    run(&sc, 3000, &o);
    CHECK(o.faulted && o.f.code == EXEC_FAULT_CONTACT, "in the zone, %.1f N vertical did not fault", sc.force_n[2]);
    sc.force_n[0] = 2.0 * (EXEC_CONTACT_FORCE_XY_N + EXEC_CONTACT_ZONE_DRAG_RATIO * press_n);
    sc.force_n[2] = -press_n;
    run(&sc, 3000, &o);
    CHECK(o.faulted && o.f.code == EXEC_FAULT_CONTACT, "in the zone, %.1f N sideways under a %.1f N press did not fault",
          sc.force_n[0], press_n);
    tap_end();
}

static void test_no_efforts(void)
{
    tap_begin("an arm node that sends no efforts: detection off after the wait, said once, never a fault");
    supervise_contact_t m;
    sup_fault_t f;
    exec_feedback_t fb;
    memset(&fb, 0, sizeof fb);
    CHECK(supervise_contact_init(&m, &UR_MODEL_UR5E, DT_S) == 0, "init");
    int said = 0, faulted = 0;
    long said_tick = -1;
    const long startup_ticks = 100, ticks = startup_ticks + (long)(2 * EXEC_CONTACT_NO_EFFORT_S / DT_S);
    for (long k = 1; k <= ticks; k++) {
        double qd[UR5E_DOF], qdd[UR5E_DOF];
        arm_q(k, fb.q_rad, qd, qdd);
        fb.valid = fb.fresh = 1;
        fb.counter = (uint16_t)k;
        faulted |= supervise_contact(&m, &fb, 0, SUP_CONTACT_NEAR, &f);
        if (supervise_contact_efforts(&m, k > startup_ticks)) {
            said++;
            said_tick = k;
        }
    }
    CHECK(!faulted, "faulted: %s", f.text);
    CHECK(said == 1 && m.detection == SUP_CONTACT_DETECTION_OFF_NO_EFFORTS, "said %d times, detection %d", said,
          m.detection);
    const double after_s = (said_tick - startup_ticks) * DT_S;
    CHECK(fabs(after_s - EXEC_CONTACT_NO_EFFORT_S) <= 2 * DT_S, "said %.3f s after start-up", after_s);
    outcome_t o;
    const scenario_t sc = {.from = -1, .to = -1};
    run(&sc, 1000, &o);
    CHECK(o.m.detection == SUP_CONTACT_DETECTION_ON && !supervise_contact_efforts(&o.m, 1), "with efforts: detection %d",
          o.m.detection);
    tap_end();
}

static void test_held_piece(void)
{
    tap_begin("the held piece is part of the model: told, no residual; not told, its weight shows");
    outcome_t o;
    scenario_t sc = {.from = -1, .to = -1, .held = 'P', .told = 'P'};
    run(&sc, 3000, &o);
    CHECK(!o.faulted && o.m.force_z_max_n < 0.05, "told: vertical residual %.3f N", o.m.force_z_max_n);
    sc.told = 0;
    run(&sc, 3000, &o);
    const double w = soma_piece_mass_kg(soma_piece('P'), SOMA_CUBE_EDGE_DEFAULT_M, SOMA_DENSITY_KG_M3) * UR5E_GRAVITY_M_S2;
    CHECK(!o.faulted && fabs(o.m.force_z_max_n - w) < 0.1 * w, "not told: vertical residual %.3f N, the piece weighs %.3f N",
          o.m.force_z_max_n, w);
    printf("# P weighs %.3f N; seen as %.3f N when the model leaves it out\n", w, o.m.force_z_max_n);
    tap_end();
}

static void test_not_judged(void)
{
    tap_begin("ticks that are not judged (grip segments) never fault, and windows touching them are skipped");
    outcome_t o;
    const scenario_t sc = {.force_n = {3.0 * EXEC_CONTACT_FORCE_XY_N, 0, 0}, .from = 500, .to = 2000, .judge_from = 2010};
    run(&sc, 3000, &o);
    CHECK(!o.faulted, "faulted: %s", o.f.text);
    CHECK(o.m.ratio_max < 0.2, "a window with unjudged ticks was judged (%.3f of the bound)", o.m.ratio_max);
    tap_end();
}

int main(void)
{
    test_quiet();
    test_sideways_push();
    test_short_spike();
    test_hard_hit();
    test_vertical();
    test_zone_press();
    test_held_piece();
    test_not_judged();
    test_no_efforts();
    return tap_done();
}
