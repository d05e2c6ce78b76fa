/* Distinct, non-trivial values for every field of every LCM type, shared by
 * the C and C++ LCM tests (C structs; strings point at static literals). */
#ifndef LCM_TEST_VALUES_H
#define LCM_TEST_VALUES_H
#include "lcmtypes/ur5e_msgs_executive_command_t.h"
#include "lcmtypes/ur5e_msgs_executive_status_t.h"
#include "lcmtypes/ur5e_msgs_joint_state_t.h"
#include "lcmtypes/ur5e_msgs_piece_observations_t.h"
#include "lcmtypes/ur5e_msgs_piece_poses_t.h"
#include "lcmtypes/ur5e_msgs_sim_status_t.h"
#include <string.h>

static inline void fill_joint_state(ur5e_msgs_joint_state_t *m)
{
    memset(m, 0, sizeof *m);
    m->utime = 1765740000123456LL;
    m->source = UR5E_MSGS_JOINT_STATE_T_SOURCE_EXECUTIVE;
    m->tick = 123456789012LL;
    for (int j = 0; j < 6; j++) {
        m->position_cmd[j] = 0.1 * j - 1.5707963267948966;
        m->velocity_cmd[j] = -0.25 * j + 0.125;
        m->position[j] = 0.1 * j - 1.5707963267948966 + 1e-7 * (j + 1);
        m->velocity[j] = -0.25 * j + 0.1251;
        m->effort[j] = 150.0 / (j + 1) - 20.0;
    }
    m->gripper_width_cmd = 0.031;
    m->gripper_rotation_cmd = -1.5707963267948966;
    m->gripper_force_max = 40.0;
    m->gripper_width = 0.0302;
    m->gripper_rotation = -1.5706;
    m->gripper_force = 38.5;
    m->gripper_status = 0x06;
}

static inline void fill_executive_status(ur5e_msgs_executive_status_t *m)
{
    memset(m, 0, sizeof *m);
    m->utime = 1765740000223456LL;
    m->state = UR5E_MSGS_EXECUTIVE_STATUS_T_STATE_FAULT;
    m->timing_mode = UR5E_MSGS_EXECUTIVE_STATUS_T_MODE_LOCKSTEP;
    m->plan_name = (char *)"formation1";
    m->segment_index = 17;
    m->segment_count = 42;
    m->segment_kind = UR5E_MSGS_EXECUTIVE_STATUS_T_SEGMENT_LINE;
    m->segment_progress = 0.625;
    m->plan_progress = 0.40476190476190477;
    m->tracking_error_pos = 0.00031;
    m->tracking_error_rot = 0.0021;
    m->tracking_error_pos_max = 0.00092;
    m->tracking_error_rot_max = 0.0043;
    m->period_us = 2000;
    m->wake_latency_min_us = 3.5;
    m->wake_latency_mean_us = 18.25;
    m->wake_latency_max_us = 412.0;
    m->missed_deadlines = 2;
    m->tick_count = 987654;
    m->can_rx_frames = 3950000;
    m->can_rx_rejected = 12;
    m->can_tx_frames = 3960000;
    m->feedback_missing_ticks = 1;
    m->fault_code = UR5E_MSGS_EXECUTIVE_STATUS_T_FAULT_TRACKING_ERROR;
    m->fault_emcy_code = 0x8611;
    m->fault_node = 2;
    m->fault_text = (char *)"tracking error 1.2 mm > 1 mm on segment 17; flight recorder: build/fr-1.txt";
}

static inline void fill_executive_command(ur5e_msgs_executive_command_t *m)
{
    memset(m, 0, sizeof *m);
    m->utime = 1765740000323456LL;
    m->command = UR5E_MSGS_EXECUTIVE_COMMAND_T_CMD_ESTOP;
    m->seq = 77;
    m->sender = (char *)"bench";
}

static inline void fill_piece_poses(ur5e_msgs_piece_poses_t *m)
{
    static char *names[7] = { (char *)"V", (char *)"L", (char *)"T", (char *)"Z",
                              (char *)"A", (char *)"", (char *)"" };
    memset(m, 0, sizeof *m);
    m->utime = 1765740000423456LL;
    m->sim_time = 12.345;
    m->count = 5;
    for (int i = 0; i < 7; i++) {
        m->name[i] = names[i];
        if (i >= 5)
            continue;
        m->position[i][0] = 0.35 + 0.01 * i;
        m->position[i][1] = -0.30 + 0.05 * i;
        m->position[i][2] = 0.015 * (i + 1);
        m->orientation[i][0] = 0.7071067811865476;
        m->orientation[i][3] = (i % 2 ? -1 : 1) * 0.7071067811865476;
        m->held[i] = (int8_t)(i == 2);
        m->at_rest[i] = (int8_t)(i != 2);
    }
}

static inline void fill_piece_observations(ur5e_msgs_piece_observations_t *m)
{
    static char *names[16];
    static char letters[16][2];
    memset(m, 0, sizeof *m);
    m->utime = 1765740000623456LL;
    m->source = (char *)"camera-1";
    m->count = 3;
    for (int i = 0; i < 16; i++) {
        letters[i][0] = i < 3 ? "BTP"[i] : 0;
        letters[i][1] = 0;
        names[i] = letters[i];
        m->name[i] = names[i];
        if (i >= 3)
            continue;
        m->position[i][0] = 0.4 + 0.01 * i;
        m->position[i][1] = 0.1 - 0.02 * i;
        m->position[i][2] = 0.015 + 0.03 * i;
        m->orientation[i][0] = 0.5;
        m->orientation[i][1] = 0.5;
        m->orientation[i][2] = -0.5;
        m->orientation[i][3] = (i % 2 ? -1 : 1) * 0.5;
        m->position_sigma[i][0] = 0.0005 * (i + 1);
        m->rotation_sigma[i][2] = 0.01 * (i + 1);
    }
}

static inline void fill_sim_status(ur5e_msgs_sim_status_t *m)
{
    memset(m, 0, sizeof *m);
    m->utime = 1765740000523456LL;
    m->sim_time = 12.346;
    m->step_count = 12346;
    m->timing_mode = UR5E_MSGS_SIM_STATUS_T_MODE_REALTIME;
    m->sync_count = 6173;
    m->last_sync_counter = 6172;
    m->real_time_factor = 0.998;
    m->arm_state = 2;
    m->gripper_state = 3;
    m->can_rx_frames = 30865;
    m->can_rx_rejected = 4;
    m->can_tx_frames = 24692;
    m->unplanned_contacts = 1;
}
#endif
