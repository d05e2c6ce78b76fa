# Generated scene: formation 4's goal structure turned and moved, new starts.
# Made by: tools/scenegen/scenegen.py moved --seed 2058 --name vr_moved_2058 -o FILE (the same arguments give the same file).
#
# Goal structure, layer by layer (one letter per cell; grid x to the right, y up,
# turned by -2.400348 rad about z; cell (0, 0) at x = 0.40668125, y = 0.296285165; pitch 0.03 m):
#   layer 0 (cell centres at z = 0.015):
#     . . . . T
#     L L L T T
#     L Z . P T
#     . Z Z . .
#     . . Z . .
#   layer 1 (cell centres at z = 0.045):
#     . . . . .
#     V A A . .
#     V V A P P
#     . . . P .
#     . . . . .
#   layer 2 (cell centres at z = 0.075):
#     . . . . .
#     . A . . .
#     . . . . .
#     . . . . .
#     . . . . .
scene: 1
name: vr_moved_2058
cube: 0.03
robot:
  model: ur5e
  home: [0, -1.5708, 1.5708, -1.5708, -1.5708, 0]
table: {xyz: [0.45, 0, -0.01], size: [0.9, 1.2, 0.02]}
pieces:
  - piece: L
    start: {xyz: [0.284843313, -0.261653668, 0.015], rpy: [1.5707963267948966, 0.0, -2.208965]}
    goal:  {xyz: [0.467449837, 0.229898579, 0.015], rpy: [3.141592653589793, 0.0, -2.400348]}
  - piece: T
    start: {xyz: [0.450934424, 0.006320089, 0.015], rpy: [0.0, -1.5707963267948966, -1.71135398038469]}
    goal:  {xyz: [0.378934389, 0.148873796, 0.015], rpy: [3.141592653589793, 0.0, 0.7412446535897931]}
  - piece: Z
    start: {xyz: [0.565801523, -0.203680672, 0.015], rpy: [0.0, -1.5707963267948966, 2.660149653589793]}
    goal:  {xyz: [0.404808584, 0.253900107, 0.015], rpy: [0.0, 0.0, -2.400348]}
  - piece: V
    start: {xyz: [0.173430038, 0.30492742, 0.015], rpy: [3.141592653589793, 0.0, -1.1550813267948965]}
    goal:  {xyz: [0.447193641, 0.252027441, 0.045], rpy: [0.0, 0.0, -2.400348]}
  - piece: P
    start: {xyz: [0.371161197, -0.474628026, 0.045], rpy: [0.0, 1.5707963267948966, 2.19252]}
    goal:  {xyz: [0.380807056, 0.191258854, 0.045], rpy: [3.141592653589793, 0.0, -2.400348]}
  - piece: A
    start: {xyz: [0.17573055, -0.521720286, 0.045], rpy: [0.0, 1.5707963267948966, 0.729864]}
    goal:  {xyz: [0.423192113, 0.189386188, 0.045], rpy: [0.0, 0.0, 0.7412446535897931]}
sequence: [L, T, Z, V, P, A]
