"""LCM channel names (msgs/LCM_CHANNELS.md): the Python twin of
msgs/lcm_channels.h (LCM_CHANNEL_<NAME> there is <NAME> here);
tests/msgs/test_lcm_channels.py checks that they agree."""

UR5E_JOINT_STATE = "UR5E_JOINT_STATE"  # joint_state_t, executive
SIM_JOINT_STATE = "SIM_JOINT_STATE"  # joint_state_t, sim
EXEC_STATUS = "EXEC_STATUS"  # executive_status_t, executive
EXEC_COMMAND = "EXEC_COMMAND"  # executive_command_t, operator tools
SIM_PIECE_POSES = "SIM_PIECE_POSES"  # piece_poses_t, sim
SIM_STATUS = "SIM_STATUS"  # sim_status_t, sim
PIECE_OBSERVATIONS = "PIECE_OBSERVATIONS"  # piece_observations_t, a camera node (the sim)

ALL = (UR5E_JOINT_STATE, SIM_JOINT_STATE, EXEC_STATUS, EXEC_COMMAND, SIM_PIECE_POSES, SIM_STATUS, PIECE_OBSERVATIONS)
