/* LCM types, C side: every type encodes and decodes through lcm-gen's C code
 * (no network): sizes agree, decoded fields equal the encoded ones, a
 * truncated buffer and a wrong fingerprint are rejected.
 * With --dump DIR it also writes each encoded message to DIR/<type>.bin for
 * the C++ and Java checks (test_lcm_types.sh). */
#include "lcmtypes/ur5e_msgs_executive_command_t.h"
#include "lcmtypes/ur5e_msgs_executive_status_t.h"
#include "lcmtypes/ur5e_msgs_joint_state_t.h"
#include "lcmtypes/ur5e_msgs_piece_poses_t.h"
#include "lcmtypes/ur5e_msgs_sim_status_t.h"
#include "lcm_test_values.h"
#include "tap.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>

#define BUF_BYTES 8192  /* larger than any of these messages */

static const char *dump_dir;

static int dump(const char *type, const uint8_t *buf, int len)
{
    if (!dump_dir)
        return 0;
    char path[512], tmp[520];
    snprintf(path, sizeof path, "%s/%s.bin", dump_dir, type);
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    FILE *f = fopen(tmp, "wb");
    if (!f) {
        fprintf(stderr, "%s: %s\n", tmp, strerror(errno));
        return -1;
    }
    int ok = fwrite(buf, 1, (size_t)len, f) == (size_t)len;
    ok = (fclose(f) == 0) && ok;
    if (!ok || rename(tmp, path) != 0) {
        fprintf(stderr, "%s: %s\n", path, strerror(errno));
        return -1;
    }
    return 0;
}

/* The checks shared by every type, written once as a macro over the
 * generated function names. */
#define ROUNDTRIP(T, NAME, msg, EQUAL)                                                         \
    do {                                                                                       \
        static uint8_t buf[BUF_BYTES], buf2[BUF_BYTES];                                        \
        int rt_size = T##_encoded_size(&(msg));                                                   \
        int rt_n = T##_encode(buf, 0, BUF_BYTES, &(msg));                                         \
        CHECK(rt_n > 8 && rt_n == rt_size, "encode returned %d, encoded_size %d", rt_n, rt_size);             \
        T out;                                                                                 \
        memset(&out, 0, sizeof out);                                                           \
        int rt_m = T##_decode(buf, 0, rt_n, &out);                                                   \
        CHECK(rt_m == rt_n, "decode consumed %d of %d bytes", rt_m, rt_n);                                 \
        if (rt_m == rt_n) {                                                                          \
            EQUAL(&(msg), &out);                                                               \
            int rt_n2 = T##_encode(buf2, 0, BUF_BYTES, &out);                                     \
            CHECK(rt_n2 == rt_n && memcmp(buf, buf2, (size_t)rt_n) == 0, "re-encode differs");         \
            T##_decode_cleanup(&out);                                                          \
        }                                                                                      \
        T trunc;                                                                               \
        memset(&trunc, 0, sizeof trunc);                                                       \
        int rt_t = T##_decode(buf, 0, rt_n - 1, &trunc);                                             \
        CHECK(rt_t < 0, "decode of %d of %d bytes returned %d", rt_n - 1, rt_n, rt_t);                     \
        T##_decode_cleanup(&trunc); /* lcm-gen's decode leaves strings allocated on failure */   \
        buf[0] ^= 0x01; /* the first 8 bytes are the type fingerprint */                       \
        T wrong;                                                                               \
        memset(&wrong, 0, sizeof wrong);                                                       \
        rt_t = T##_decode(buf, 0, rt_n, &wrong);                                                     \
        CHECK(rt_t < 0, "decode with a corrupted fingerprint returned %d", rt_t);                    \
        T##_decode_cleanup(&wrong);                                                            \
        buf[0] ^= 0x01;                                                                        \
        CHECK(dump(NAME, buf, rt_n) == 0, "cannot dump %s", NAME);                                \
    } while (0)

#define EQ_ARR(a, b, field) CHECK(memcmp((a)->field, (b)->field, sizeof (a)->field) == 0, #field " differs")
#define EQ(a, b, field) CHECK((a)->field == (b)->field, #field " differs")
#define EQ_STR(a, b, field) CHECK(strcmp((a)->field, (b)->field) == 0, #field " '%s' != '%s'", (a)->field, (b)->field)

static void eq_joint_state(const ur5e_msgs_joint_state_t *a, const ur5e_msgs_joint_state_t *b)
{
    EQ(a, b, utime); EQ(a, b, source); EQ(a, b, tick);
    EQ_ARR(a, b, position_cmd); EQ_ARR(a, b, velocity_cmd); EQ_ARR(a, b, position);
    EQ_ARR(a, b, velocity); EQ_ARR(a, b, effort);
    EQ(a, b, gripper_width_cmd); EQ(a, b, gripper_rotation_cmd); EQ(a, b, gripper_force_max);
    EQ(a, b, gripper_width); EQ(a, b, gripper_rotation); EQ(a, b, gripper_force);
    EQ(a, b, gripper_status);
}

static void eq_status(const ur5e_msgs_executive_status_t *a, const ur5e_msgs_executive_status_t *b)
{
    EQ(a, b, utime); EQ(a, b, state); EQ(a, b, timing_mode); EQ_STR(a, b, plan_name);
    EQ(a, b, segment_index); EQ(a, b, segment_count); EQ(a, b, segment_kind);
    EQ(a, b, segment_progress); EQ(a, b, plan_progress);
    EQ(a, b, tracking_error_pos); EQ(a, b, tracking_error_rot);
    EQ(a, b, tracking_error_pos_max); EQ(a, b, tracking_error_rot_max);
    EQ(a, b, period_us); EQ(a, b, wake_latency_min_us); EQ(a, b, wake_latency_mean_us);
    EQ(a, b, wake_latency_max_us); EQ(a, b, missed_deadlines); EQ(a, b, tick_count);
    EQ(a, b, can_rx_frames); EQ(a, b, can_rx_rejected); EQ(a, b, can_tx_frames);
    EQ(a, b, feedback_missing_ticks); EQ(a, b, fault_code); EQ(a, b, fault_emcy_code);
    EQ(a, b, fault_node); EQ_STR(a, b, fault_text);
}

static void eq_command(const ur5e_msgs_executive_command_t *a, const ur5e_msgs_executive_command_t *b)
{
    EQ(a, b, utime); EQ(a, b, command); EQ(a, b, seq); EQ_STR(a, b, sender);
}

static void eq_pieces(const ur5e_msgs_piece_poses_t *a, const ur5e_msgs_piece_poses_t *b)
{
    EQ(a, b, utime); EQ(a, b, sim_time); EQ(a, b, count);
    for (int i = 0; i < 7; i++)
        EQ_STR(a, b, name[i]);
    EQ_ARR(a, b, position); EQ_ARR(a, b, orientation); EQ_ARR(a, b, held); EQ_ARR(a, b, at_rest);
}

static void eq_obs(const ur5e_msgs_piece_observations_t *a, const ur5e_msgs_piece_observations_t *b)
{
    EQ(a, b, utime); EQ_STR(a, b, source); EQ(a, b, count);
    for (int i = 0; i < 16; i++)
        EQ_STR(a, b, name[i]);
    EQ_ARR(a, b, position); EQ_ARR(a, b, orientation); EQ_ARR(a, b, position_sigma); EQ_ARR(a, b, rotation_sigma);
}

static void eq_sim(const ur5e_msgs_sim_status_t *a, const ur5e_msgs_sim_status_t *b)
{
    EQ(a, b, utime); EQ(a, b, sim_time); EQ(a, b, step_count); EQ(a, b, timing_mode);
    EQ(a, b, sync_count); EQ(a, b, last_sync_counter); EQ(a, b, real_time_factor);
    EQ(a, b, arm_state); EQ(a, b, gripper_state); EQ(a, b, can_rx_frames);
    EQ(a, b, can_rx_rejected); EQ(a, b, can_tx_frames); EQ(a, b, unplanned_contacts);
}

int main(int argc, char **argv)
{
    if (argc == 3 && strcmp(argv[1], "--dump") == 0)
        dump_dir = argv[2];

    tap_begin("lcm C: joint_state_t round trip");
    { ur5e_msgs_joint_state_t m; fill_joint_state(&m); ROUNDTRIP(ur5e_msgs_joint_state_t, "joint_state_t", m, eq_joint_state); }
    tap_end();

    tap_begin("lcm C: executive_status_t round trip");
    { ur5e_msgs_executive_status_t m; fill_executive_status(&m); ROUNDTRIP(ur5e_msgs_executive_status_t, "executive_status_t", m, eq_status); }
    tap_end();

    tap_begin("lcm C: executive_command_t round trip");
    { ur5e_msgs_executive_command_t m; fill_executive_command(&m); ROUNDTRIP(ur5e_msgs_executive_command_t, "executive_command_t", m, eq_command); }
    tap_end();

    tap_begin("lcm C: piece_poses_t round trip");
    { ur5e_msgs_piece_poses_t m; fill_piece_poses(&m); ROUNDTRIP(ur5e_msgs_piece_poses_t, "piece_poses_t", m, eq_pieces); }
    tap_end();

    tap_begin("lcm C: piece_observations_t round trip");
    { ur5e_msgs_piece_observations_t m; fill_piece_observations(&m); ROUNDTRIP(ur5e_msgs_piece_observations_t, "piece_observations_t", m, eq_obs); }
    tap_end();

    tap_begin("lcm C: sim_status_t round trip");
    { ur5e_msgs_sim_status_t m; fill_sim_status(&m); ROUNDTRIP(ur5e_msgs_sim_status_t, "sim_status_t", m, eq_sim); }
    tap_end();

    tap_begin("lcm C: state and command constants as the issue lists them");
    CHECK(UR5E_MSGS_EXECUTIVE_STATUS_T_STATE_INIT == 0 && UR5E_MSGS_EXECUTIVE_STATUS_T_STATE_READY == 1 &&
          UR5E_MSGS_EXECUTIVE_STATUS_T_STATE_RUNNING == 2 && UR5E_MSGS_EXECUTIVE_STATUS_T_STATE_PAUSED == 3 &&
          UR5E_MSGS_EXECUTIVE_STATUS_T_STATE_DONE == 4 && UR5E_MSGS_EXECUTIVE_STATUS_T_STATE_FAULT == 5 &&
          UR5E_MSGS_EXECUTIVE_STATUS_T_STATE_ESTOP == 6, "state constants");
    CHECK(UR5E_MSGS_EXECUTIVE_COMMAND_T_CMD_PAUSE != UR5E_MSGS_EXECUTIVE_COMMAND_T_CMD_RESUME &&
          UR5E_MSGS_EXECUTIVE_COMMAND_T_CMD_ABORT != UR5E_MSGS_EXECUTIVE_COMMAND_T_CMD_ESTOP &&
          UR5E_MSGS_EXECUTIVE_COMMAND_T_CMD_PAUSE != 0, "command constants distinct and nonzero");
    tap_end();
    return tap_done();
}
