/* LCM channel names (msgs/LCM_CHANNELS.md): the one list for C and C++.
 * msgs/lcm_channels.py is its Python twin; tests/msgs/test_lcm_channels.py
 * checks that the two and the table in LCM_CHANNELS.md agree. */
#ifndef MSGS_LCM_CHANNELS_H
#define MSGS_LCM_CHANNELS_H

#define LCM_CHANNEL_UR5E_JOINT_STATE "UR5E_JOINT_STATE" /* joint_state_t, executive */
#define LCM_CHANNEL_SIM_JOINT_STATE  "SIM_JOINT_STATE"  /* joint_state_t, sim */
#define LCM_CHANNEL_EXEC_STATUS      "EXEC_STATUS"      /* executive_status_t, executive */
#define LCM_CHANNEL_EXEC_COMMAND     "EXEC_COMMAND"     /* executive_command_t, operator tools */
#define LCM_CHANNEL_SIM_PIECE_POSES  "SIM_PIECE_POSES"  /* piece_poses_t, sim */
#define LCM_CHANNEL_SIM_STATUS       "SIM_STATUS"       /* sim_status_t, sim */
#define LCM_CHANNEL_PIECE_OBSERVATIONS "PIECE_OBSERVATIONS" /* piece_observations_t, a camera node (the sim) */

#endif
