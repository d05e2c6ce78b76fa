# Formation 2: five pieces, two layers. Z (turned over) and L in the bottom
# layer, B bridges L with one cell down to the table, V and T on top.
# requires-regrasp: Z
#
# Why Z needs a re-grasp: Z starts lying flat (rpy 0, yawed) and its goal is the
# same flat piece turned over (roll pi) in the bottom layer, its cells one
# layer (0.030 m) high. At the start the only usable grasps approach from
# above (s1 = the top face, pads on a pair of vertical faces): the bottom
# face lies on the table, so no pad and no approach there, and a side
# approach puts the palm (0.050 m along TCP x, vertical then) around a TCP
# at most 0.030 m high, i.e. into the table. Carried to the goal, a grasp
# from above becomes one from below: if the pads turn the piece by r in
# [-pi/2, pi/2] about the closing axis, the approach direction at the goal
# has an upward component cos(r) >= 0, so for |r| < pi/2 the hand comes from
# below the table, and for r = +-pi/2 it is horizontal with the palm around
# a TCP at most 0.018 m high (the fingertips, 0.012 m past the TCP, had to
# stay above the table at the start), again into the table. So no single
# grasp carries it, with or without pad rotation (default gripper). One
# intermediate pose on its side (for example roll pi/2, standing on an edge)
# joins start and goal.
#
# Goal structure, layer by layer (x to the right, y up, one letter per cell;
# the grid starts at x = 0.4, y = -0.04, cell pitch 0.030 m):
#   layer 0 (cell centres at z = 0.015):
#     . Z . . .
#     Z Z L B .
#     Z . L L L
#     . . . . .
#   layer 1 (cell centres at z = 0.045):
#     . . B . .
#     V V B B .
#     V . T T T
#     . . . T .
scene: 1
name: formation2
cube: 0.030
robot:
  model: ur5e
  home: [0, -1.5708, 1.5708, -1.5708, -1.5708, 0]
table: {xyz: [0.45, 0, -0.01], size: [0.9, 1.2, 0.02]}
pieces:
  - piece: Z
    start: {xyz: [0.372, 0.335, 0.015], rpy: [0, 0, -0.4]}
    goal:  {xyz: [0.4, 0.02, 0.015], rpy: [3.141592653589793, 0, 0]}
  - piece: L
    start: {xyz: [0.394, -0.308, 0.075], rpy: [0, 1.5707963267948966, 0.2]}
    goal:  {xyz: [0.46, -0.01, 0.015], rpy: [0, 0, 0]}
  - piece: B
    start: {xyz: [0.195, 0.482, 0.015], rpy: [0, -1.5707963267948966, 1]}
    goal:  {xyz: [0.46, 0.02, 0.045], rpy: [0, 0, 0]}
  - piece: V
    start: {xyz: [0.187, -0.464, 0.015], rpy: [0, -1.5707963267948966, 0]}
    goal:  {xyz: [0.4, 0.02, 0.045], rpy: [0, 0, -1.5707963267948966]}
  - piece: T
    start: {xyz: [0.571, 0.185, 0.015], rpy: [0, 0, 0.9]}
    goal:  {xyz: [0.49, -0.01, 0.045], rpy: [0, 0, -1.5707963267948966]}
sequence: [Z, L, B, V, T]
