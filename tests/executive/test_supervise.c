/* The supervision rules (executive/supervise.c) driven without a bus: a node
 * table and a clock made here, tick by tick. Heartbeat loss after the
 * timeout (not one millisecond before), feedback timeout in real time and in
 * lockstep, start-up (go, and the timeout naming what was missing), node
 * emergencies and node states, and a quiet run that raises nothing. */
#include <string.h>

#include "../tap.h"
#include "exec_core.h"
#include "exec_limits.h"
#include "supervise.h"

#define MS 1000000LL   /* [ns] */
#define PERIOD_NS (2 * MS)
#define T0 (1000 * MS)   /* start of the loop (a heartbeat at 0 would read as none) [ns] */

static exec_node_t g_nodes[EXEC_NODE_TABLE_SIZE];

static void heartbeat(int node, int64_t t_ns, uint8_t state)
{
    g_nodes[node].last_ns = t_ns;
    g_nodes[node].state = state;
}

/* Supervisor past start-up at t0 with both nodes OPERATIONAL. */
static void started(supervise_t *s, int lockstep, int hb_timeout_ms, int64_t t0)
{
    memset(g_nodes, 0, sizeof g_nodes);
    supervise_init(s, lockstep, hb_timeout_ms, 5000, PERIOD_NS, t0);
    heartbeat(UR5E_CAN_NODE_ARM, t0, UR5E_CAN_STATE_READY);
    heartbeat(UR5E_CAN_NODE_GRIPPER, t0, UR5E_CAN_STATE_READY);
    sup_fault_t f;
    char why[128];
    CHECK(supervise_startup(s, t0, g_nodes, 1, &f, why, sizeof why) == SUP_START_GO, "start-up did not go");
    heartbeat(UR5E_CAN_NODE_ARM, t0, UR5E_CAN_STATE_OPERATIONAL);
    heartbeat(UR5E_CAN_NODE_GRIPPER, t0, UR5E_CAN_STATE_OPERATIONAL);
}

static void test_quiet(void)
{
    tap_begin("supervise: a quiet run (heartbeats at 10 Hz, feedback every tick) raises nothing in 10 s");
    for (int lockstep = 0; lockstep <= 1; lockstep++) {
        supervise_t s;
        const int64_t t0 = 1000 * MS;
        started(&s, lockstep, (int)UR5E_CAN_HEARTBEAT_TIMEOUT_MS, t0);
        int faults = 0;
        for (int64_t t = t0; t < t0 + 10000 * MS; t += PERIOD_NS) {
            if ((t - t0) % (100 * MS) == 0) {
                heartbeat(UR5E_CAN_NODE_ARM, t, UR5E_CAN_STATE_OPERATIONAL);
                heartbeat(UR5E_CAN_NODE_GRIPPER, t, UR5E_CAN_STATE_OPERATIONAL);
            }
            sup_fault_t f;
            faults += supervise_nodes(&s, t, g_nodes, NULL, &f);
            faults += supervise_feedback(&s, 1, 0, &f);
            if (lockstep) faults += supervise_feedback_waited(&s, 0, 7, 0, &f);
        }
        CHECK(faults == 0, "lockstep %d: %d faults", lockstep, faults);
        CHECK(s.feedback_missing_ticks == 0 && s.feedback_missing_run_max == 0 && !s.sim_silent,
              "lockstep %d: missing %lld, run %lld, silent %d", lockstep, (long long)s.feedback_missing_ticks,
              (long long)s.feedback_missing_run_max, s.sim_silent);
    }
    tap_end();
}

static void test_heartbeat_loss(void)
{
    tap_begin("supervise: heartbeat loss faults just after the timeout, naming the node; not before start-up");
    const int timeouts[] = {(int)UR5E_CAN_HEARTBEAT_TIMEOUT_MS, (int)UR5E_CAN_LOCKSTEP_HEARTBEAT_TIMEOUT_MS, 100};
    for (int k = 0; k < 3; k++) {
        for (int node = (int)UR5E_CAN_NODE_ARM; node <= (int)UR5E_CAN_NODE_GRIPPER; node++) {
            supervise_t s;
            const int64_t t0 = 5000 * MS;
            started(&s, 0, timeouts[k], t0);
            const int other = node == UR5E_CAN_NODE_ARM ? UR5E_CAN_NODE_GRIPPER : UR5E_CAN_NODE_ARM;
            int64_t first_fault = -1;
            sup_fault_t f;
            for (int64_t t = t0; t < t0 + 3 * timeouts[k] * MS && first_fault < 0; t += MS) {
                heartbeat(other, t, UR5E_CAN_STATE_OPERATIONAL);   /* only the other node keeps talking */
                if (supervise_nodes(&s, t, g_nodes, NULL, &f)) first_fault = t;
            }
            CHECK(first_fault == t0 + (timeouts[k] + 1) * MS, "timeout %d ms node %d: fault after %lld ms",
                  timeouts[k], node, (long long)((first_fault - t0) / MS));
            CHECK(f.code == EXEC_FAULT_HEARTBEAT_LOSS && f.node == node, "code %d node %d", f.code, f.node);
            CHECK(strstr(f.text, node == UR5E_CAN_NODE_ARM ? "arm node lost" : "gripper node lost") != NULL,
                  "text: %s", f.text);
        }
    }
    supervise_t s;
    memset(g_nodes, 0, sizeof g_nodes);
    supervise_init(&s, 0, 350, 5000, PERIOD_NS, 0);
    sup_fault_t f;
    CHECK(supervise_nodes(&s, 60000 * MS, g_nodes, NULL, &f) == 0, "heartbeat fault before start-up: %s", f.text);
    tap_end();
}

static void test_feedback_timeout(void)
{
    tap_begin("supervise: no feedback for EXEC_FEEDBACK_MAX_MISSING_TICKS + 1 ticks faults in real time only; "
              "lockstep SYNC timeout");
    supervise_t s;
    sup_fault_t f;
    started(&s, 0, 350, T0);
    int at = -1;
    for (int i = 1; i <= 3 * EXEC_FEEDBACK_MAX_MISSING_TICKS && at < 0; i++)
        if (supervise_feedback(&s, 0, 0, &f)) at = i;
    CHECK(at == EXEC_FEEDBACK_MAX_MISSING_TICKS + 1, "fault at missing tick %d", at);
    CHECK(f.code == EXEC_FAULT_FEEDBACK_TIMEOUT && f.node == UR5E_CAN_NODE_ARM && s.sim_silent, "code %d node %d silent %d",
          f.code, f.node, s.sim_silent);
    CHECK(s.feedback_missing_ticks == at && s.feedback_missing_run_max == at, "missing %lld run %lld",
          (long long)s.feedback_missing_ticks, (long long)s.feedback_missing_run_max);
    CHECK(supervise_feedback(&s, 0, 1, &f) == 0, "a second fault once terminal");
    CHECK(s.feedback_missing_run_max == at, "the run kept counting in a terminal state: %lld",
          (long long)s.feedback_missing_run_max);
    CHECK(supervise_feedback(&s, 1, 1, &f) == 0 && s.missing_run == 0, "fresh feedback did not reset the run");

    started(&s, 1, 2000, T0);   /* lockstep: missing sets are counted, the wait's timeout is the fault */
    int lock_faults = 0;
    for (int i = 0; i < 3 * EXEC_FEEDBACK_MAX_MISSING_TICKS; i++) lock_faults += supervise_feedback(&s, 0, 0, &f);
    CHECK(lock_faults == 0 && !s.sim_silent, "lockstep: %d faults from missing ticks", lock_faults);
    CHECK(supervise_feedback_wait_ms(&s, 0) == 5000, "lockstep wait %d ms", supervise_feedback_wait_ms(&s, 0));
    CHECK(supervise_feedback_waited(&s, 1, 41, 0, &f) == 1 && f.code == EXEC_FAULT_FEEDBACK_TIMEOUT &&
              strstr(f.text, "SYNC 41 within 5000 ms") != NULL && s.sim_silent,
          "lockstep timeout: code %d text %s", f.code, f.text);
    CHECK(supervise_feedback_wait_ms(&s, 1) == (int)(PERIOD_NS / MS) + 1, "after the sim went silent: %d ms",
          supervise_feedback_wait_ms(&s, 1));
    supervise_init(&s, 1, 2000, 5000, PERIOD_NS, 0);
    CHECK(supervise_feedback_wait_ms(&s, 0) == EXEC_LOCKSTEP_STARTUP_RETRY_MS &&
              supervise_feedback_waited(&s, 1, 3, 0, &f) == 0 && !s.sim_silent,
          "before start-up an unanswered SYNC is retried, not a fault");
    tap_end();
}

static void test_startup(void)
{
    tap_begin("supervise: start-up goes when both nodes are READY with feedback, times out after "
              "EXEC_STARTUP_TIMEOUT_S naming what was missing");
    supervise_t s;
    sup_fault_t f;
    char why[128];
    memset(g_nodes, 0, sizeof g_nodes);
    supervise_init(&s, 0, 350, 5000, PERIOD_NS, 0);
    const int64_t limit = (int64_t)(EXEC_STARTUP_TIMEOUT_S * 1e9);
    heartbeat(UR5E_CAN_NODE_ARM, 10 * MS, UR5E_CAN_STATE_READY);
    CHECK(supervise_startup(&s, limit, g_nodes, 1, &f, why, sizeof why) == SUP_START_WAIT && !s.started,
          "at the limit: not yet a timeout");
    CHECK(supervise_startup(&s, limit + 1, g_nodes, 0, &f, why, sizeof why) == SUP_START_TIMEOUT && s.started,
          "just after the limit: no timeout");
    CHECK(f.code == EXEC_FAULT_FEEDBACK_TIMEOUT && strcmp(why, "no gripper heartbeat; no feedback") == 0,
          "code %d, why '%s'", f.code, why);

    memset(g_nodes, 0, sizeof g_nodes);
    supervise_init(&s, 0, 350, 5000, PERIOD_NS, 0);
    heartbeat(UR5E_CAN_NODE_ARM, 10 * MS, UR5E_CAN_STATE_READY);
    heartbeat(UR5E_CAN_NODE_GRIPPER, 10 * MS, UR5E_CAN_STATE_BOOT);
    CHECK(supervise_startup(&s, 20 * MS, g_nodes, 1, &f, why, sizeof why) == SUP_START_WAIT, "gripper in BOOT: went");
    heartbeat(UR5E_CAN_NODE_GRIPPER, 30 * MS, UR5E_CAN_STATE_READY);
    CHECK(supervise_startup(&s, 40 * MS, g_nodes, 0, &f, why, sizeof why) == SUP_START_WAIT, "no feedback yet: went");
    CHECK(supervise_startup(&s, 42 * MS, g_nodes, 1, &f, why, sizeof why) == SUP_START_GO && s.started, "did not go");
    CHECK(supervise_startup(&s, limit * 2, g_nodes, 1, &f, why, sizeof why) == SUP_START_WAIT, "start-up twice");
    tap_end();
}

static void test_emergency(void)
{
    tap_begin("supervise: an EMCY faults at once (also before start-up), and so does a node in FAULT or ESTOP");
    supervise_t s;
    sup_fault_t f;
    memset(g_nodes, 0, sizeof g_nodes);
    supervise_init(&s, 0, 350, 5000, PERIOD_NS, 0);
    const ur5e_can_emcy_t e = {.node_id = UR5E_CAN_NODE_GRIPPER, .error_code = 0x8130, .node_state = UR5E_CAN_STATE_HOLD,
                               .detail = 1};
    CHECK(supervise_nodes(&s, 0, g_nodes, &e, &f) == 1 && f.code == EXEC_FAULT_NODE_EMERGENCY && f.emcy_code == 0x8130 &&
              f.node == UR5E_CAN_NODE_GRIPPER,
          "before start-up: code %d emcy 0x%x node %d", f.code, f.emcy_code, f.node);
    CHECK(strstr(f.text, "emergency from gripper node: code 0x8130 (detail 1") != NULL, "text: %s", f.text);
    const uint8_t bad[2] = {UR5E_CAN_STATE_FAULT, UR5E_CAN_STATE_ESTOP};
    for (int i = 0; i < 2; i++) {
        started(&s, 0, 350, T0);
        heartbeat(UR5E_CAN_NODE_ARM, T0 + 10 * MS, bad[i]);
        CHECK(supervise_nodes(&s, T0 + 20 * MS, g_nodes, NULL, &f) == 1 && f.code == EXEC_FAULT_NODE_EMERGENCY &&
                  f.node == UR5E_CAN_NODE_ARM && strstr(f.text, i ? "state ESTOP" : "state FAULT") != NULL,
              "arm in state %u: code %d text %s", bad[i], f.code, f.text);
    }
    started(&s, 0, 350, T0);
    CHECK(supervise_nodes(&s, T0 + 1000 * MS, g_nodes, &e, &f) == 1 && f.code == EXEC_FAULT_NODE_EMERGENCY,
          "the emergency is reported before the heartbeat loss of the same tick (code %d)", f.code);
    tap_end();
}

static void test_arm_model(void)
{
    tap_begin("supervise: the arm's reported model against the plan's: go when equal, a distinct fault "
              "naming both when not, wait for a report until EXEC_STARTUP_TIMEOUT_S");
    supervise_t s;
    sup_fault_t f;
    supervise_init(&s, 0, 350, 5000, PERIOD_NS, 0);
    const int64_t limit = (int64_t)(EXEC_STARTUP_TIMEOUT_S * 1e9);
    for (int k = 0; k < UR_NUM_MODELS; k++) {
        const ur_model_t *m = ur_model_at(k);
        CHECK(supervise_arm_model(&s, 0, m->code, m, &f) == SUP_START_GO, "%s: same model refused", m->name);
    }
    memset(&f, 0, sizeof f);
    CHECK(supervise_arm_model(&s, 0, UR_MODEL_CODE_UR5E, &UR_MODEL_UR10E, &f) == SUP_START_TIMEOUT &&
              f.code == EXEC_FAULT_ARM_MODEL && f.node == UR5E_CAN_NODE_ARM,
          "mismatch: code %d node %d", f.code, f.node);
    CHECK(strstr(f.text, "the plan is for a ur10e but the arm node reports a ur5e") != NULL, "text '%s'", f.text);
    CHECK(supervise_arm_model(&s, 0, 77, &UR_MODEL_UR5E, &f) == SUP_START_TIMEOUT && strstr(f.text, "unknown"),
          "unknown code: '%s'", f.text);
    CHECK(supervise_arm_model(&s, limit, 0, &UR_MODEL_UR5E, &f) == SUP_START_WAIT, "no report yet: not waiting");
    memset(&f, 0, sizeof f);
    CHECK(supervise_arm_model(&s, limit + 1, 0, &UR_MODEL_UR5E, &f) == SUP_START_TIMEOUT &&
              f.code == EXEC_FAULT_ARM_MODEL && strstr(f.text, "did not report its model"),
          "no report in time: code %d '%s'", f.code, f.text);
    tap_end();
}

int main(void)
{
    test_arm_model();
    test_quiet();
    test_heartbeat_loss();
    test_feedback_timeout();
    test_startup();
    test_emergency();
    return tap_done();
}
