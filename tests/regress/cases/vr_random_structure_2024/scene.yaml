# Generated scene: a random structure of 2 piece(s), at most 3 layer(s).
# Made by: tools/scenegen/scenegen.py random-structure --seed 2024 --name vr_random_structure_2024 -o FILE (the same arguments give the same file).
#
# Goal structure, layer by layer (one letter per cell; grid x to the right, y up,
# turned by -1.04161 rad about z; cell (0, 0) at x = 0.377819349, y = 0.137548692; pitch 0.03 m):
#   layer 0 (cell centres at z = 0.015):
#     P P .
#     . P .
#     T T T
#   layer 1 (cell centres at z = 0.045):
#     . P .
#     . . .
#     . T .
scene: 1
name: vr_random_structure_2024
cube: 0.03
robot:
  model: ur5e
  home: [0, -1.5708, 1.5708, -1.5708, -1.5708, 0]
table: {xyz: [0.45, 0, -0.01], size: [0.9, 1.2, 0.02]}
pieces:
  - piece: P
    start: {xyz: [0.170435392, -0.288213091, 0.045], rpy: [-1.5707963267948966, 0.0, 2.6724596535897933]}
    goal:  {xyz: [0.444757371, 0.141942016, 0.015], rpy: [0.0, 0.0, 2.099982653589793]}
  - piece: T
    start: {xyz: [0.270837004, -0.219640587, 0.045], rpy: [0.0, 1.5707963267948966, -2.516961]}
    goal:  {xyz: [0.392964283, 0.111652148, 0.015], rpy: [0.0, -1.5707963267948966, -2.6124063267948965]}
