# Formation 1 for the UR3e (robot.model: ur3e): the same four pieces, the
# same goal structure and sequence as formation1.yaml, placed within the
# UR3e's short reach (|a2| + |a3| = 0.457 m against the UR5e's 0.817 m):
# the goal structure moved 0.16 m towards the base (grid from x = 0.23,
# y = -0.06), each start at 0.65 of its formation-1 distance from the base
# (0.32 to 0.34 m), the table 0.6 x 0.8 m. L still needs its re-grasp (the
# reason in formation1.yaml does not depend on the arm).
# requires-regrasp: L
#
# Goal structure, layer by layer (x to the right, y up, one letter per cell;
# the grid starts at x = 0.23, y = -0.06, cell pitch 0.030 m):
#   layer 0 (cell centres at z = 0.015):
#     . P . .
#     P P . .
#     . L L L
#     . L V V
#     . . . V
#   layer 1 (cell centres at z = 0.045):
#     . . . .
#     . P . .
#     . . T .
#     . T T T
#     . . . .
scene: 1
name: ur3e_formation1
cube: 0.030
robot:
  model: ur3e
  home: [0, -1.5708, 1.5708, -1.5708, -1.5708, 0]
table: {xyz: [0.3, 0, -0.01], size: [0.6, 0.8, 0.02]}
pieces:
  - piece: L
    start: {xyz: [0.256, 0.200, 0.015], rpy: [0, 0, 0.6]}
    goal:  {xyz: [0.260, 0, 0.015], rpy: [3.141592653589793, 0, 0]}
  - piece: V
    start: {xyz: [0.249, -0.209, 0.015], rpy: [1.5707963267948966, 0, 0]}
    goal:  {xyz: [0.320, -0.03, 0.015], rpy: [0, 0, 3.141592653589793]}
  - piece: T
    start: {xyz: [0.116, 0.318, 0.015], rpy: [3.141592653589793, 0, 0.3]}
    goal:  {xyz: [0.290, -0.03, 0.045], rpy: [0, 0, 1.5707963267948966]}
  - piece: P
    start: {xyz: [0.111, -0.305, 0.045], rpy: [0, 1.5707963267948966, -0.5]}
    goal:  {xyz: [0.260, 0.03, 0.015], rpy: [0, 0, 1.5707963267948966]}
sequence: [L, V, T, P]
