# Generated scene: formation 2's goal structure in place, new starts.
# Made by: tools/scenegen/scenegen.py new-starts --seed 3041 --name vr_new_starts_3041 -o FILE (the same arguments give the same file).
#
# Goal structure, layer by layer (one letter per cell; grid x to the right, y up,
# turned by 0 rad about z; cell (0, 0) at x = 0.4, y = -0.04; pitch 0.03 m):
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
name: vr_new_starts_3041
cube: 0.03
robot:
  model: ur5e
  home: [0, -1.5708, 1.5708, -1.5708, -1.5708, 0]
table: {xyz: [0.45, 0, -0.01], size: [0.9, 1.2, 0.02]}
pieces:
  - piece: Z
    start: {xyz: [0.329778672, 0.1806035, 0.045], rpy: [0.0, 1.5707963267948966, -2.4443476535897934]}
    goal:  {xyz: [0.4, 0.02, 0.015], rpy: [3.141592653589793, 0.0, 0.0]}
  - piece: L
    start: {xyz: [0.444988206, 0.363284713, 0.015], rpy: [0.0, 0.0, -0.026036653589793023]}
    goal:  {xyz: [0.46, -0.01, 0.015], rpy: [0.0, 0.0, 0.0]}
  - piece: B
    start: {xyz: [0.240513751, 0.325332161, 0.045], rpy: [0.0, 1.5707963267948966, -1.80521798038469]}
    goal:  {xyz: [0.46, 0.02, 0.045], rpy: [0.0, 0.0, 0.0]}
  - piece: V
    start: {xyz: [0.247691093, -0.328554329, 0.015], rpy: [0.0, -1.5707963267948966, -2.887113]}
    goal:  {xyz: [0.4, 0.02, 0.045], rpy: [3.141592653589793, 0.0, 0.0]}
  - piece: T
    start: {xyz: [0.543929923, 0.128714407, 0.045], rpy: [0.0, 1.5707963267948966, -2.274237]}
    goal:  {xyz: [0.49, -0.01, 0.045], rpy: [0.0, 0.0, -1.5707963267948966]}
sequence: [Z, L, B, V, T]
