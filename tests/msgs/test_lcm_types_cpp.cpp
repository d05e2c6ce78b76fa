// LCM types, C++ side, against the C side: the C++ classes decode the bytes
// the C code encoded and re-encode them to the same bytes (same fingerprint
// and layout), and the decoded fields are the C values.
#include "ur5e_msgs/executive_command_t.hpp"
#include "ur5e_msgs/executive_status_t.hpp"
#include "ur5e_msgs/joint_state_t.hpp"
#include "ur5e_msgs/piece_observations_t.hpp"
#include "ur5e_msgs/piece_poses_t.hpp"
#include "ur5e_msgs/sim_status_t.hpp"
#include "lcm_test_values.h"
#include "tap.h"

#include <cstring>
#include <string>
#include <vector>

template <typename Cpp, typename C>
static bool cross(const char *name, const C &cmsg, int (*c_encode)(void *, int, int, const C *),
                  int (*c_size)(const C *), Cpp &out)
{
    std::vector<uint8_t> cbuf((size_t)c_size(&cmsg));
    int n = c_encode(cbuf.data(), 0, (int)cbuf.size(), &cmsg);
    CHECK(n == (int)cbuf.size(), "%s: C encode %d", name, n);
    int m = out.decode(cbuf.data(), 0, n);
    CHECK(m == n, "%s: C++ decode of the C bytes returned %d of %d", name, m, n);
    CHECK(out.getEncodedSize() == n, "%s: C++ size %d, C %d", name, out.getEncodedSize(), n);
    std::vector<uint8_t> pbuf((size_t)out.getEncodedSize());
    int k = out.encode(pbuf.data(), 0, (int)pbuf.size());
    CHECK(k == n && std::memcmp(pbuf.data(), cbuf.data(), (size_t)n) == 0, "%s: C++ re-encode differs", name);
    return m == n;
}

int main()
{
    tap_begin("lcm C++: joint_state_t decodes C bytes, same values, same bytes");
    {
        ur5e_msgs_joint_state_t c; fill_joint_state(&c);
        ur5e_msgs::joint_state_t p{};
        if (cross("joint_state_t", c, ur5e_msgs_joint_state_t_encode, ur5e_msgs_joint_state_t_encoded_size, p)) {
            CHECK(p.utime == c.utime && p.tick == c.tick && p.source == c.source, "header fields");
            for (int j = 0; j < 6; j++)
                CHECK(p.position[j] == c.position[j] && p.effort[j] == c.effort[j] &&
                      p.velocity_cmd[j] == c.velocity_cmd[j], "joint %d", j);
            CHECK(p.gripper_width == c.gripper_width && p.gripper_status == c.gripper_status, "gripper");
        }
    }
    tap_end();

    tap_begin("lcm C++: executive_status_t decodes C bytes, same values, same bytes");
    {
        ur5e_msgs_executive_status_t c; fill_executive_status(&c);
        ur5e_msgs::executive_status_t p{};
        if (cross("executive_status_t", c, ur5e_msgs_executive_status_t_encode, ur5e_msgs_executive_status_t_encoded_size, p)) {
            CHECK(p.state == ur5e_msgs::executive_status_t::STATE_FAULT, "state");
            CHECK(p.fault_text == std::string(c.fault_text) && p.plan_name == std::string(c.plan_name), "strings");
            CHECK(p.wake_latency_max_us == c.wake_latency_max_us && p.missed_deadlines == c.missed_deadlines, "timing");
            CHECK(p.tracking_error_pos_max == c.tracking_error_pos_max, "tracking");
        }
    }
    tap_end();

    tap_begin("lcm C++: executive_command_t decodes C bytes, same values, same bytes");
    {
        ur5e_msgs_executive_command_t c; fill_executive_command(&c);
        ur5e_msgs::executive_command_t p{};
        if (cross("executive_command_t", c, ur5e_msgs_executive_command_t_encode, ur5e_msgs_executive_command_t_encoded_size, p))
            CHECK(p.command == ur5e_msgs::executive_command_t::CMD_ESTOP && p.seq == 77 && p.sender == "bench", "fields");
    }
    tap_end();

    tap_begin("lcm C++: piece_poses_t decodes C bytes, same values, same bytes");
    {
        ur5e_msgs_piece_poses_t c; fill_piece_poses(&c);
        ur5e_msgs::piece_poses_t p{};
        if (cross("piece_poses_t", c, ur5e_msgs_piece_poses_t_encode, ur5e_msgs_piece_poses_t_encoded_size, p)) {
            CHECK(p.count == 5 && p.name[4] == "A" && p.name[6].empty(), "names");
            CHECK(p.position[3][2] == c.position[3][2] && p.orientation[1][3] == c.orientation[1][3], "poses");
            CHECK(p.held[2] == 1 && p.at_rest[2] == 0, "flags");
        }
    }
    tap_end();

    tap_begin("lcm C++: piece_observations_t decodes C bytes, same values, same bytes");
    {
        ur5e_msgs_piece_observations_t c; fill_piece_observations(&c);
        ur5e_msgs::piece_observations_t p{};
        if (cross("piece_observations_t", c, ur5e_msgs_piece_observations_t_encode,
                  ur5e_msgs_piece_observations_t_encoded_size, p)) {
            CHECK(p.count == 3 && p.source == "camera-1" && p.name[2] == "P" && p.name[5].empty(), "names");
            CHECK(p.position[2][2] == c.position[2][2] && p.orientation[1][3] == c.orientation[1][3] &&
                      p.rotation_sigma[2][2] == c.rotation_sigma[2][2], "poses and sigmas");
        }
    }
    tap_end();

    tap_begin("lcm C++: sim_status_t decodes C bytes, same values, same bytes");
    {
        ur5e_msgs_sim_status_t c; fill_sim_status(&c);
        ur5e_msgs::sim_status_t p{};
        if (cross("sim_status_t", c, ur5e_msgs_sim_status_t_encode, ur5e_msgs_sim_status_t_encoded_size, p))
            CHECK(p.step_count == c.step_count && p.unplanned_contacts == 1 && p.real_time_factor == c.real_time_factor, "fields");
    }
    tap_end();
    return tap_done();
}
