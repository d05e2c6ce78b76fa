# Formation 1 for the UR16e (robot.model: ur16e): formation1.yaml as it
# is, with the UR16e (|a2| + |a3| = 0.838 m, the UR10e's wrists and base).
# requires-regrasp: L
#
# Goal structure, layer by layer (x to the right, y up, one letter per cell;
# the grid starts at x = 0.39, y = -0.06, cell pitch 0.030 m):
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
name: ur16e_formation1
cube: 0.030
robot:
  model: ur16e
  home: [0, -1.5708, 1.5708, -1.5708, -1.5708, 0]
table: {xyz: [0.45, 0, -0.01], size: [0.9, 1.2, 0.02]}
pieces:
  - piece: L
    start: {xyz: [0.394, 0.308, 0.015], rpy: [0, 0, 0.6]}
    goal:  {xyz: [0.42, 0, 0.015], rpy: [3.141592653589793, 0, 0]}
  - piece: V
    start: {xyz: [0.383, -0.321, 0.015], rpy: [1.5707963267948966, 0, 0]}
    goal:  {xyz: [0.48, -0.03, 0.015], rpy: [0, 0, 3.141592653589793]}
  - piece: T
    start: {xyz: [0.178, 0.489, 0.015], rpy: [3.141592653589793, 0, 0.3]}
    goal:  {xyz: [0.45, -0.03, 0.045], rpy: [0, 0, 1.5707963267948966]}
  - piece: P
    start: {xyz: [0.171, -0.47, 0.045], rpy: [0, 1.5707963267948966, -0.5]}
    goal:  {xyz: [0.42, 0.03, 0.015], rpy: [0, 0, 1.5707963267948966]}
sequence: [L, V, T, P]
