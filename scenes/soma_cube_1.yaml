# Generated scene: the 3x3x3 Soma cube, solution 206 of the 240 distinct ones
# (tools/scenegen/soma_cube.py, canonical order), in one of its symmetric copies,
# built bottom-up in the order the pieces are listed.
# Made by: tools/scenegen/scenegen.py cube --seed 1 --name soma_cube_1 -o FILE (the same arguments give the same file).
#
# Goal structure, layer by layer (one letter per cell; grid x to the right, y up,
# turned by 2.952004 rad about z; cell (0, 0) at x = 0.452068223, y = -0.104207334; pitch 0.03 m):
#   layer 0 (cell centres at z = 0.015):
#     A P P
#     A A P
#     T T T
#   layer 1 (cell centres at z = 0.045):
#     Z Z P
#     V A B
#     L T B
#   layer 2 (cell centres at z = 0.075):
#     V Z Z
#     V B B
#     L L L
scene: 1
name: soma_cube_1
cube: 0.03
robot:
  model: ur5e
  home: [0, -1.5708, 1.5708, -1.5708, -1.5708, 0]
table: {xyz: [0.45, 0, -0.01], size: [0.9, 1.2, 0.02]}
pieces:
  - piece: T
    start: {xyz: [0.215505199, -0.267422386, 0.015], rpy: [0.0, -1.5707963267948966, 2.983003]}
    goal:  {xyz: [0.422605768, -0.098553686, 0.015], rpy: [0.0, -1.5707963267948966, 1.3812076732051035]}
  - piece: A
    start: {xyz: [0.240138397, 0.190481943, 0.015], rpy: [0.0, 0.0, 1.3220396535897931]}
    goal:  {xyz: [0.446414575, -0.133669789, 0.015], rpy: [0.0, 0.0, 2.952004]}
  - piece: P
    start: {xyz: [0.580446624, -0.043749128, 0.015], rpy: [0.0, 0.0, -0.24161332679489664]}
    goal:  {xyz: [0.381836017, -0.151824948, 0.015], rpy: [0.0, 0.0, -0.18958865358979315]}
  - piece: B
    start: {xyz: [0.14826608, 0.350666285, 0.015], rpy: [1.5707963267948966, 0.0, 1.357336]}
    goal:  {xyz: [0.387489665, -0.122362493, 0.075], rpy: [0.0, 1.5707963267948966, -1.7603849803846898]}
  - piece: L
    start: {xyz: [0.341465308, 0.032037829, 0.015], rpy: [0.0, -1.5707963267948966, -2.009192653589793]}
    goal:  {xyz: [0.452068223, -0.104207334, 0.075], rpy: [-1.5707963267948966, 0.0, 2.952004]}
  - piece: Z
    start: {xyz: [0.290960437, -0.38809462, 0.045], rpy: [0.0, 1.5707963267948966, -0.6593196732051037]}
    goal:  {xyz: [0.411298472, -0.157478597, 0.075], rpy: [0.0, 1.5707963267948966, 1.3812076732051035]}
  - piece: V
    start: {xyz: [0.535151794, 0.14711604, 0.015], rpy: [3.141592653589793, 0.0, -0.9026516732051032]}
    goal:  {xyz: [0.446414575, -0.133669789, 0.075], rpy: [-1.5707963267948966, 0.0, -1.7603849803846898]}
