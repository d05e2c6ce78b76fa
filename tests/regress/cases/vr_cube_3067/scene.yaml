# Generated scene: the 3x3x3 Soma cube, solution 141 of the 240 distinct ones
# (tools/scenegen/soma_cube.py, canonical order), in one of its symmetric copies,
# built bottom-up in the order the pieces are listed.
# Made by: tools/scenegen/scenegen.py cube --seed 3067 --name vr_cube_3067 -o FILE (the same arguments give the same file).
#
# Goal structure, layer by layer (one letter per cell; grid x to the right, y up,
# turned by -1.322324 rad about z; cell (0, 0) at x = 0.317235163, y = 0.216649427; pitch 0.03 m):
#   layer 0 (cell centres at z = 0.015):
#     P P B
#     P B B
#     L L L
#   layer 1 (cell centres at z = 0.045):
#     P Z Z
#     A B T
#     A V L
#   layer 2 (cell centres at z = 0.075):
#     Z Z T
#     A A T
#     V V T
scene: 1
name: vr_cube_3067
cube: 0.03
robot:
  model: ur5e
  home: [0, -1.5708, 1.5708, -1.5708, -1.5708, 0]
table: {xyz: [0.45, 0, -0.01], size: [0.9, 1.2, 0.02]}
pieces:
  - piece: L
    start: {xyz: [0.143478246, -0.239710945, 0.015], rpy: [1.5707963267948966, 0.0, -1.0520613267948966]}
    goal:  {xyz: [0.331990572, 0.158492073, 0.015], rpy: [1.5707963267948966, 0.0, 1.8192686535897933]}
  - piece: P
    start: {xyz: [0.516748754, -0.279338579, 0.045], rpy: [0.0, 1.5707963267948966, 0.9793853267948965]}
    goal:  {xyz: [0.375392517, 0.231404837, 0.015], rpy: [1.5707963267948966, 0.0, -1.322324]}
  - piece: B
    start: {xyz: [0.353385459, 0.455946619, 0.015], rpy: [1.5707963267948966, 0.0, 0.6732036732051035]}
    goal:  {xyz: [0.361069249, 0.165869778, 0.015], rpy: [3.141592653589793, 0.0, 1.8192686535897933]}
  - piece: A
    start: {xyz: [0.231918971, 0.38065984, 0.015], rpy: [0.0, -1.5707963267948966, 1.060917]}
    goal:  {xyz: [0.34631384, 0.224027132, 0.075], rpy: [0.0, 1.5707963267948966, -2.8931203267948966]}
  - piece: V
    start: {xyz: [0.180768093, -0.41647378, 0.015], rpy: [1.5707963267948966, 0.0, -0.794617]}
    goal:  {xyz: [0.324612867, 0.18757075, 0.075], rpy: [-1.5707963267948966, 0.0, 1.8192686535897933]}
  - piece: Z
    start: {xyz: [0.301114172, -0.153975499, 0.015], rpy: [0.0, 0.0, -0.7246256535897931]}
    goal:  {xyz: [0.382770222, 0.202326159, 0.045], rpy: [0.0, -1.5707963267948966, -2.8931203267948966]}
  - piece: T
    start: {xyz: [0.57030085, 0.227060356, 0.015], rpy: [0.0, -1.5707963267948966, 0.7837556732051034]}
    goal:  {xyz: [0.361069249, 0.165869778, 0.075], rpy: [0.0, 1.5707963267948966, -1.322324]}
