# Generated scene: formation 3's goal structure turned and moved, new starts.
# Made by: tools/scenegen/scenegen.py moved --seed 2022 --name vr_moved_2022 -o FILE (the same arguments give the same file).
#
# Goal structure, layer by layer (one letter per cell; grid x to the right, y up,
# turned by -2.352667 rad about z; cell (0, 0) at x = 0.38642264, y = 0.105083526; pitch 0.03 m):
#   layer 0 (cell centres at z = 0.015):
#     T . . .
#     T T P P
#     T B B P
#     . B . .
#   layer 1 (cell centres at z = 0.045):
#     V . . .
#     V V . P
#     . . B .
#     . . . .
scene: 1
name: vr_moved_2022
cube: 0.03
robot:
  model: ur5e
  home: [0, -1.5708, 1.5708, -1.5708, -1.5708, 0]
table: {xyz: [0.45, 0, -0.01], size: [0.9, 1.2, 0.02]}
pieces:
  - piece: T
    start: {xyz: [0.265038664, 0.245509983, 0.045], rpy: [-1.5707963267948966, 0.0, -0.1538116732051033]}
    goal:  {xyz: [0.428998441, 0.062807042, 0.015], rpy: [0.0, 0.0, -2.352667]}
  - piece: P
    start: {xyz: [0.5901008, 0.127021846, 0.045], rpy: [-1.5707963267948966, 0.0, 0.7164386732051032]}
    goal:  {xyz: [0.365583714, -0.00105666, 0.015], rpy: [0.0, 0.0, 0.7889256535897934]}
  - piece: V
    start: {xyz: [0.21109906, -0.211533698, 0.015], rpy: [0.0, 0.0, -0.456553]}
    goal:  {xyz: [0.428998441, 0.062807042, 0.045], rpy: [0.0, 0.0, -2.352667]}
  - piece: B
    start: {xyz: [0.168908831, 0.520147616, 0.015], rpy: [1.5707963267948966, 0.0, -3.1120656535897933]}
    goal:  {xyz: [0.386572298, 0.062657383, 0.015], rpy: [3.141592653589793, 0.0, -2.352667]}
