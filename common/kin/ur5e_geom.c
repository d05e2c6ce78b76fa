/* UR5e collision shapes and link inertials (see ur5e_geom.h): the UR5e
 * instance of ur_models.c, whose table UR_MODEL_UR5E holds the values. C99. */
#include "kin/ur5e_geom.h"

int ur5e_shapes(ur5e_shape_t out[UR5E_MAX_SHAPES]) { return ur_shapes(&UR_MODEL_UR5E, out); }

int ur5e_shape_poses_from_frames(const double frames[UR5E_DOF + 1][16],
                                 double T_base_shape[UR5E_MAX_SHAPES][16])
{
    return ur_shape_poses_from_frames(&UR_MODEL_UR5E, frames, T_base_shape);
}

int ur5e_shape_poses(const double q[UR5E_DOF], double T_base_shape[UR5E_MAX_SHAPES][16])
{
    return ur_shape_poses(&UR_MODEL_UR5E, q, T_base_shape);
}

int ur5e_shapes_may_collide(int i, int j) { return ur_shapes_may_collide(&UR_MODEL_UR5E, i, j); }

int ur5e_shape_touches_flange_tool(int i) { return ur_shape_touches_flange_tool(&UR_MODEL_UR5E, i); }

int ur5e_link_inertial(int link, ur5e_inertial_t *out) { return ur_link_inertial(&UR_MODEL_UR5E, link, out); }
