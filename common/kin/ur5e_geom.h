/* UR5e collision geometry and link inertials: one source of truth for the
 * planner (libccd), the sim (ODE) and the tests. C99, no allocation.
 *
 * Shapes
 *  - A small fixed set of convex primitives, each fixed to one DH link frame
 *    (frame index 0..6 as returned by ur5e_fk_frames: 0 = robot base,
 *    6 = flange). The gripper is NOT included: its boxes come from gripper.h
 *    (they are attached to the flange, frame 6).
 *  - T_link_shape places the shape's own frame in its link frame (row-major
 *    4x4). In the shape frame:
 *      UR5E_SHAPE_CAPSULE: axis along shape z, the segment runs from
 *        z = -length_m/2 to +length_m/2, hemispherical caps of radius_m
 *        beyond each end (total extent length_m + 2 radius_m). This is ODE's
 *        dCreateCapsule(space, radius, length) convention.
 *      UR5E_SHAPE_BOX: centred at the origin, full edge lengths size_m[0..2]
 *        along shape x, y, z (the gripper_box_t convention).
 *    Fields not used by a kind are 0.
 *  - Sizes: link lengths and joint-axis offsets come from the DH table plus
 *    the real arm's lateral offsets along the joint axes (upper arm tube
 *    0.138 m along the shoulder axis, forearm 0.007 m, wrist 1 at d4);
 *    diameters from the UR5e datasheet / collision meshes: base 0.13 m box
 *    (the real base is a 0.149 m cylinder), shoulder 0.12 m, upper arm
 *    0.108 m, elbow 0.10 m, forearm 0.086 m, wrists 0.09 m, wrist 3 0.08 m.
 *    The base box spans z = 0.002 .. 0.088 m, i.e. it stays clear of a
 *    support surface at z = 0 of the base frame.
 *
 * Self-collision
 *  - ur5e_shapes_may_collide(i, j) is 0 for pairs that must be ignored:
 *    the same shape, shapes on the same link, and shapes on adjacent links
 *    (link numbers differing by 1; consecutive links always touch at their
 *    joint). Every other pair must be checked. The arm is collision-free at
 *    the home configuration [0, -pi/2, pi/2, -pi/2, -pi/2, 0] (tested).
 *  - A tool mounted at the flange (the gripper palm) touches the shapes on
 *    link 6; ignore tool-vs-link-6 pairs (ur5e_shape_touches_flange_tool).
 *
 * Inertials (for the sim)
 *  - Masses are Universal Robots' published UR5e link masses. The centre of
 *    mass of each link (in its DH frame) is UR's published dynamics data;
 *    the inertia tensor is an approximation: a solid cylinder of the link's
 *    mass along its main shape's axis, through the COM.
 */
#ifndef UR5E_GEOM_H
#define UR5E_GEOM_H

#include "kin/ur5e_kin.h"
#include "kin/ur_model.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The UR5e instance of ur_model.h's shapes and inertials (table UR_MODEL_UR5E). */
#define UR5E_SHAPE_CAPSULE UR_SHAPE_CAPSULE
#define UR5E_SHAPE_BOX     UR_SHAPE_BOX

#define UR5E_MAX_SHAPES UR_MAX_SHAPES   /* capacity of every shape array below */

/* One shape (ur_model.h ur_shape_t): link, kind, T_link_shape, radius_m,
 * length_m, size_m, name. */
typedef ur_shape_t ur5e_shape_t;

/* Number of shapes actually used (<= UR5E_MAX_SHAPES). */
#define UR5E_NUM_SHAPES (UR_MODEL_UR5E.num_shapes)

/* Copies the shape table into out[0 .. UR5E_NUM_SHAPES-1]; returns UR5E_NUM_SHAPES. */
int ur5e_shapes(ur5e_shape_t out[UR5E_MAX_SHAPES]);

/* World (robot base frame) pose of every shape for configuration q:
 * T_base_shape[k] = frames[shape k's link] * T_link_shape. Returns UR5E_NUM_SHAPES.
 * Premultiply by the robot base's pose in the world for world coordinates. */
int ur5e_shape_poses(const double q[UR5E_DOF], double T_base_shape[UR5E_MAX_SHAPES][16]);

/* The same from link frames already computed with ur5e_fk_frames. */
int ur5e_shape_poses_from_frames(const double frames[UR5E_DOF + 1][16],
                                 double T_base_shape[UR5E_MAX_SHAPES][16]);

/* 1 when shapes i and j (0 .. UR5E_NUM_SHAPES-1) must be checked against
 * each other for self-collision, 0 when the pair is ignored (same shape, same
 * link or adjacent links) or an index is out of range. */
int ur5e_shapes_may_collide(int i, int j);

/* 1 when shape i touches a tool mounted at the flange by construction (its
 * link is 6), so tool-vs-shape-i must be ignored; else 0. */
int ur5e_shape_touches_flange_tool(int i);

/* Inertial parameters of link 1..6 in its DH frame (ur_model.h ur_inertial_t). */
typedef ur_inertial_t ur5e_inertial_t;

/* Fills out for link 1..6; returns 0, or -1 for a link outside 1..6. */
int ur5e_link_inertial(int link, ur5e_inertial_t *out);

#ifdef __cplusplus
}
#endif
#endif
