/* LCM over a real (namespace-private) multicast loopback: one message of each
 * type is published on its channel (msgs/LCM_CHANNELS.md) and received back
 * by a subscriber in the same process, fields intact. Run only through
 * test_lcm_pubsub.sh, which puts it in a private network namespace. */
#include "lcm_channels.h"
#include "lcmtypes/ur5e_msgs_executive_command_t.h"
#include "lcmtypes/ur5e_msgs_executive_status_t.h"
#include "lcmtypes/ur5e_msgs_joint_state_t.h"
#include "lcmtypes/ur5e_msgs_piece_poses_t.h"
#include "lcmtypes/ur5e_msgs_sim_status_t.h"
#include "lcm_test_values.h"
#include "tap.h"

#include <lcm/lcm.h>
#include <string.h>

#define LCM_URL "udpm://239.255.76.67:7667?ttl=0"
#define RECV_TIMEOUT_MS 2000  /* per message; loopback delivery takes microseconds */

static int got_js, got_status, got_cmd, got_pieces, got_sim;
static ur5e_msgs_joint_state_t sent_js;
static ur5e_msgs_executive_status_t sent_status;
static ur5e_msgs_executive_command_t sent_cmd;
static ur5e_msgs_piece_poses_t sent_pieces;
static ur5e_msgs_sim_status_t sent_sim;

static void on_js(const lcm_recv_buf_t *rb, const char *ch, const ur5e_msgs_joint_state_t *m, void *u)
{
    (void)rb; (void)u;
    got_js = !strcmp(ch, LCM_CHANNEL_UR5E_JOINT_STATE) && m->tick == sent_js.tick &&
             !memcmp(m->position, sent_js.position, sizeof m->position) &&
             m->gripper_width == sent_js.gripper_width ? 1 : -1;
}
static void on_status(const lcm_recv_buf_t *rb, const char *ch, const ur5e_msgs_executive_status_t *m, void *u)
{
    (void)rb; (void)u;
    got_status = !strcmp(ch, LCM_CHANNEL_EXEC_STATUS) && m->state == sent_status.state &&
                 !strcmp(m->fault_text, sent_status.fault_text) &&
                 m->wake_latency_max_us == sent_status.wake_latency_max_us ? 1 : -1;
}
static void on_cmd(const lcm_recv_buf_t *rb, const char *ch, const ur5e_msgs_executive_command_t *m, void *u)
{
    (void)rb; (void)u;
    got_cmd = !strcmp(ch, LCM_CHANNEL_EXEC_COMMAND) && m->command == sent_cmd.command && m->seq == sent_cmd.seq ? 1 : -1;
}
static void on_pieces(const lcm_recv_buf_t *rb, const char *ch, const ur5e_msgs_piece_poses_t *m, void *u)
{
    (void)rb; (void)u;
    got_pieces = !strcmp(ch, LCM_CHANNEL_SIM_PIECE_POSES) && m->count == sent_pieces.count &&
                 !strcmp(m->name[1], "L") && !memcmp(m->orientation, sent_pieces.orientation, sizeof m->orientation) ? 1 : -1;
}
static void on_sim(const lcm_recv_buf_t *rb, const char *ch, const ur5e_msgs_sim_status_t *m, void *u)
{
    (void)rb; (void)u;
    got_sim = !strcmp(ch, LCM_CHANNEL_SIM_STATUS) && m->step_count == sent_sim.step_count ? 1 : -1;
}

/* Handles incoming messages until *flag is set or the timeout passes. */
static void wait_for(lcm_t *lcm, const int *flag)
{
    for (int waited = 0; *flag == 0 && waited < RECV_TIMEOUT_MS; waited += 100)
        if (lcm_handle_timeout(lcm, 100) < 0)
            break;
}

int main(void)
{
    tap_begin("lcm pub/sub: create " LCM_URL);
    lcm_t *lcm = lcm_create(LCM_URL);
    CHECK(lcm != NULL, "lcm_create failed (multicast route on lo missing?)");
    tap_end();
    if (!lcm)
        return tap_done();
    fill_joint_state(&sent_js);
    fill_executive_status(&sent_status);
    fill_executive_command(&sent_cmd);
    fill_piece_poses(&sent_pieces);
    fill_sim_status(&sent_sim);
    /* lcm_destroy does not free the generated subscriptions: unsubscribe each */
    ur5e_msgs_joint_state_t_subscription_t *s_js =
        ur5e_msgs_joint_state_t_subscribe(lcm, LCM_CHANNEL_UR5E_JOINT_STATE, on_js, NULL);
    ur5e_msgs_executive_status_t_subscription_t *s_status =
        ur5e_msgs_executive_status_t_subscribe(lcm, LCM_CHANNEL_EXEC_STATUS, on_status, NULL);
    ur5e_msgs_executive_command_t_subscription_t *s_cmd =
        ur5e_msgs_executive_command_t_subscribe(lcm, LCM_CHANNEL_EXEC_COMMAND, on_cmd, NULL);
    ur5e_msgs_piece_poses_t_subscription_t *s_pieces =
        ur5e_msgs_piece_poses_t_subscribe(lcm, LCM_CHANNEL_SIM_PIECE_POSES, on_pieces, NULL);
    ur5e_msgs_sim_status_t_subscription_t *s_sim =
        ur5e_msgs_sim_status_t_subscribe(lcm, LCM_CHANNEL_SIM_STATUS, on_sim, NULL);
    tap_begin("lcm pub/sub: subscribe to every channel");
    CHECK(s_js && s_status && s_cmd && s_pieces && s_sim, "a subscribe failed");
    tap_end();

    tap_begin("lcm pub/sub: UR5E_JOINT_STATE joint_state_t received intact");
    CHECK(ur5e_msgs_joint_state_t_publish(lcm, LCM_CHANNEL_UR5E_JOINT_STATE, &sent_js) == 0, "publish");
    wait_for(lcm, &got_js);
    CHECK(got_js == 1, got_js ? "fields differ" : "not received");
    tap_end();
    tap_begin("lcm pub/sub: EXEC_STATUS executive_status_t received intact");
    CHECK(ur5e_msgs_executive_status_t_publish(lcm, LCM_CHANNEL_EXEC_STATUS, &sent_status) == 0, "publish");
    wait_for(lcm, &got_status);
    CHECK(got_status == 1, got_status ? "fields differ" : "not received");
    tap_end();
    tap_begin("lcm pub/sub: EXEC_COMMAND executive_command_t received intact");
    CHECK(ur5e_msgs_executive_command_t_publish(lcm, LCM_CHANNEL_EXEC_COMMAND, &sent_cmd) == 0, "publish");
    wait_for(lcm, &got_cmd);
    CHECK(got_cmd == 1, got_cmd ? "fields differ" : "not received");
    tap_end();
    tap_begin("lcm pub/sub: SIM_PIECE_POSES piece_poses_t received intact");
    CHECK(ur5e_msgs_piece_poses_t_publish(lcm, LCM_CHANNEL_SIM_PIECE_POSES, &sent_pieces) == 0, "publish");
    wait_for(lcm, &got_pieces);
    CHECK(got_pieces == 1, got_pieces ? "fields differ" : "not received");
    tap_end();
    tap_begin("lcm pub/sub: SIM_STATUS sim_status_t received intact");
    CHECK(ur5e_msgs_sim_status_t_publish(lcm, LCM_CHANNEL_SIM_STATUS, &sent_sim) == 0, "publish");
    wait_for(lcm, &got_sim);
    CHECK(got_sim == 1, got_sim ? "fields differ" : "not received");
    tap_end();
    ur5e_msgs_sim_status_t_unsubscribe(lcm, s_sim);
    ur5e_msgs_piece_poses_t_unsubscribe(lcm, s_pieces);
    ur5e_msgs_executive_command_t_unsubscribe(lcm, s_cmd);
    ur5e_msgs_executive_status_t_unsubscribe(lcm, s_status);
    ur5e_msgs_joint_state_t_unsubscribe(lcm, s_js);
    lcm_destroy(lcm);
    return tap_done();
}
