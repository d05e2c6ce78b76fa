/* The executive's LCM side (lcm_io) over real LCM (udpm on the loopback of a
 * private network namespace: run through tests/executive/lcm_io.sh):
 * commands decoded without allocation (fingerprint checked, sender copied),
 * a repeated seq ignored, an e-stop not overwritten by a later command,
 * malformed messages rejected and counted; EXEC_STATUS and UR5E_JOINT_STATE
 * published from fixed buffers decode with the generated code. */
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../tap.h"
#include "lcm_io.h"

static lcm_io_t g_io;

static ur5e_msgs_executive_status_t g_rx_status;
static int g_rx_status_n;
static char g_rx_plan[64], g_rx_fault[256];
static ur5e_msgs_joint_state_t g_rx_js;
static int g_rx_js_n;

static void on_status(const lcm_recv_buf_t *rb, const char *ch, const ur5e_msgs_executive_status_t *m, void *u)
{
    (void)rb, (void)ch, (void)u;
    g_rx_status = *m;
    snprintf(g_rx_plan, sizeof g_rx_plan, "%s", m->plan_name);
    snprintf(g_rx_fault, sizeof g_rx_fault, "%s", m->fault_text);
    g_rx_status.plan_name = g_rx_plan;
    g_rx_status.fault_text = g_rx_fault;
    g_rx_status_n++;
}

static void on_js(const lcm_recv_buf_t *rb, const char *ch, const ur5e_msgs_joint_state_t *m, void *u)
{
    (void)rb, (void)ch, (void)u;
    g_rx_js = *m;
    g_rx_js_n++;
}

/* Let both ends handle traffic for up to ms. */
static void pump(lcm_t *peer, int ms)
{
    for (int i = 0; i < ms / 5; i++) {
        struct pollfd p = {.fd = lcm_get_fileno(peer), .events = POLLIN, .revents = 0};
        if (poll(&p, 1, 5) > 0) lcm_handle(peer);
        lcm_io_poll(&g_io);
    }
}

static void send_cmd(lcm_t *peer, int8_t cmd, int64_t seq, const char *sender)
{
    char s[64];
    snprintf(s, sizeof s, "%s", sender);
    ur5e_msgs_executive_command_t m = {.utime = 1, .command = cmd, .seq = seq, .sender = s};
    ur5e_msgs_executive_command_t_publish(peer, LCM_IO_CHANNEL_COMMAND, &m);
}

int main(void)
{
    const char *url = getenv("LCM_DEFAULT_URL");
    tap_begin("lcm_io: commands decoded, repeats ignored, e-stop sticky, garbage rejected");
    if (!CHECK(url != NULL && strstr(url, "ttl=0") != NULL, "LCM_DEFAULT_URL with ttl=0 not set (run lcm_io.sh)")) {
        tap_end();
        return tap_done();
    }
    CHECK(lcm_io_open(&g_io, url) == 0, "lcm_io_open");
    lcm_t *peer = lcm_create(url);
    CHECK(peer != NULL, "peer lcm_create");
    if (!peer || !g_io.lcm) {
        if (peer) lcm_destroy(peer);
        lcm_io_close(&g_io);
        tap_end();
        return tap_done();
    }
    /* The typed subscriptions are allocated by the generated code: each is
     * released by its _unsubscribe (lcm_destroy frees only LCM's own part). */
    ur5e_msgs_executive_status_t_subscription_t *sub_status =
        ur5e_msgs_executive_status_t_subscribe(peer, LCM_IO_CHANNEL_STATUS, on_status, NULL);
    ur5e_msgs_joint_state_t_subscription_t *sub_js =
        ur5e_msgs_joint_state_t_subscribe(peer, LCM_IO_CHANNEL_JOINT_STATE, on_js, NULL);
    CHECK(sub_status != NULL && sub_js != NULL, "peer subscriptions");

    send_cmd(peer, UR5E_MSGS_EXECUTIVE_COMMAND_T_CMD_PAUSE, 7, "bench-operator-with-a-long-name-that-is-truncated-at-63-chars-xxxxxxxx");
    pump(peer, 300);
    CHECK(g_io.commands_received == 1, "received %lld", (long long)g_io.commands_received);
    CHECK(strlen(g_io.pending_sender) == 63 && strncmp(g_io.pending_sender, "bench-operator", 14) == 0, "sender '%s'",
          g_io.pending_sender);
    CHECK(lcm_io_take_command(&g_io) == EXEC_CMD_PAUSE, "pause not delivered");
    CHECK(lcm_io_take_command(&g_io) == EXEC_CMD_NONE, "taken twice");

    send_cmd(peer, UR5E_MSGS_EXECUTIVE_COMMAND_T_CMD_RESUME, 7, "x");   /* same seq: ignored */
    pump(peer, 200);
    CHECK(lcm_io_take_command(&g_io) == EXEC_CMD_NONE, "repeated seq acted on");

    send_cmd(peer, UR5E_MSGS_EXECUTIVE_COMMAND_T_CMD_ESTOP, 8, "x");
    send_cmd(peer, UR5E_MSGS_EXECUTIVE_COMMAND_T_CMD_RESUME, 9, "x");
    pump(peer, 300);
    CHECK(lcm_io_take_command(&g_io) == EXEC_CMD_ESTOP, "e-stop overwritten by a later command");

    uint8_t junk[40];
    memset(junk, 0xA5, sizeof junk);
    lcm_publish(peer, LCM_IO_CHANNEL_COMMAND, junk, sizeof junk);   /* wrong fingerprint */
    send_cmd(peer, 9, 10, "x");                                      /* undefined command */
    pump(peer, 300);
    CHECK(g_io.commands_rejected == 2 && lcm_io_take_command(&g_io) == EXEC_CMD_NONE, "rejected %lld",
          (long long)g_io.commands_rejected);
    tap_end();

    tap_begin("lcm_io: EXEC_STATUS and UR5E_JOINT_STATE from fixed buffers decode with the generated code");
    char plan[] = "formation1", fault[] = "tracking error 0.002 m; flight recorder: /tmp/x";
    ur5e_msgs_executive_status_t st;
    memset(&st, 0, sizeof st);
    st.utime = 123456;
    st.state = UR5E_MSGS_EXECUTIVE_STATUS_T_STATE_FAULT;
    st.timing_mode = UR5E_MSGS_EXECUTIVE_STATUS_T_MODE_LOCKSTEP;
    st.plan_name = plan;
    st.segment_index = 3;
    st.segment_count = 12;
    st.tracking_error_pos_max = 0.00042;
    st.missed_deadlines = 5;
    st.fault_code = UR5E_MSGS_EXECUTIVE_STATUS_T_FAULT_TRACKING_ERROR;
    st.fault_text = fault;
    CHECK(lcm_io_publish_status(&g_io, &st) == 0, "publish status");
    ur5e_msgs_joint_state_t js;
    memset(&js, 0, sizeof js);
    js.tick = 99;
    js.position_cmd[5] = -1.25;
    js.gripper_status = 6;
    CHECK(lcm_io_publish_joint_state(&g_io, &js) == 0, "publish joint state");
    pump(peer, 300);
    CHECK(g_rx_status_n == 1 && g_rx_status.state == st.state && g_rx_status.segment_index == 3 &&
              g_rx_status.tracking_error_pos_max == 0.00042 && g_rx_status.missed_deadlines == 5 &&
              strcmp(g_rx_plan, plan) == 0 && strcmp(g_rx_fault, fault) == 0,
          "status: n %d state %d plan '%s' fault '%s'", g_rx_status_n, g_rx_status.state, g_rx_plan, g_rx_fault);
    CHECK(g_rx_js_n == 1 && g_rx_js.tick == 99 && g_rx_js.position_cmd[5] == -1.25 && g_rx_js.gripper_status == 6,
          "joint state: n %d tick %lld", g_rx_js_n, (long long)g_rx_js.tick);
    /* Teardown in reverse order of creation. */
    if (sub_js) CHECK(ur5e_msgs_joint_state_t_unsubscribe(peer, sub_js) == 0, "unsubscribe joint state");
    if (sub_status) CHECK(ur5e_msgs_executive_status_t_unsubscribe(peer, sub_status) == 0, "unsubscribe status");
    tap_end();
    lcm_destroy(peer);
    lcm_io_close(&g_io);
    return tap_done();
}
