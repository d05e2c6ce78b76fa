// CAN frames the sim tests feed to a sim::Node, made with the protocol codec
// (msgs/can/ur5e_can.h): what the executive would send.
#pragma once

#include <linux/can.h>

#include <cstdint>

extern "C" {
#include "can/ur5e_can.h"
}

namespace simtest {

inline struct can_frame nmt(uint8_t cmd, uint8_t node)
{
    ur5e_can_nmt_t m{cmd, node};
    struct can_frame f;
    ur5e_can_encode_nmt(&m, &f);
    return f;
}

inline struct can_frame sync_frame(uint16_t n)
{
    ur5e_can_sync_t m{n};
    struct can_frame f;
    ur5e_can_encode_sync(&m, &f);
    return f;
}

// The executive's heartbeat in the given node state.
inline struct can_frame exec_hb(uint8_t state, uint8_t seq)
{
    ur5e_can_heartbeat_t m{};
    m.node_id = UR5E_CAN_NODE_EXECUTIVE;
    m.state = state;
    m.seq = seq;
    struct can_frame f;
    ur5e_can_encode_heartbeat(&m, &f);
    return f;
}

}  // namespace simtest
