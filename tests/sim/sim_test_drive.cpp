#include "sim_test_drive.hpp"

#include "sim_test_scene.hpp"

namespace simtest {

// Home such that the TCP starts above the grasp point (no long joint move).
bool ik_tcp(const scene::Scene &sc, const Eigen::Isometry3d &T_world_tcp, double q[UR5E_DOF])
{
    gripper_params_t gp = sc.gripper;
    double T_ft[16], T_tf[16], T[16], Tw[16];
    gripper_tcp_in_flange(&gp, T_ft);
    kin_mat_inv(T_ft, T_tf);
    rowmajor_from_iso(T_world_tcp, Tw);
    kin_mat_mul(Tw, T_tf, T);
    const double q_ref[UR5E_DOF] = {-1.2, -1.6, 1.6, -1.57, -1.57, 0};  // elbow up, wrist down
    return ur5e_ik_nearest(T, q_ref, q) == 0;
}

scene::Scene scene_with_home(char piece, const Eigen::Vector3d &start, const Eigen::Vector3d &pre_tcp)
{
    scene::Scene sc = simtest::make_scene(simtest::piece_yaml(piece, start.x(), start.y(), start.z(), 0, start.x(),
                                                              start.y() + 0.1, start.z(), 0));
    double q[UR5E_DOF];
    if (!ik_tcp(sc, grasp_pose(pre_tcp), q)) return sc;  // caller sees the wrong home as failures
    for (int i = 0; i < UR5E_DOF; i++) sc.home[i] = q[i];
    return sc;
}

}  // namespace simtest
