# Generated scene: the 3x3x3 Soma cube, solution 201 of the 240 distinct ones
# (tools/scenegen/soma_cube.py, canonical order), in one of its symmetric copies,
# built bottom-up in the order the pieces are listed.
# Made by: tools/scenegen/scenegen.py cube --seed 1002 --name soma_cube_4 -o FILE (the same arguments give the same file).
#
# Goal structure, layer by layer (one letter per cell; grid x to the right, y up,
# turned by -0.828295 rad about z; cell (0, 0) at x = 0.353777509, y = 0.227403675; pitch 0.03 m):
#   layer 0 (cell centres at z = 0.015):
#     L L L
#     V V A
#     V Z Z
#   layer 1 (cell centres at z = 0.045):
#     L A A
#     T B A
#     Z Z P
#   layer 2 (cell centres at z = 0.075):
#     T B B
#     T B P
#     T P P
scene: 1
name: soma_cube_4
cube: 0.03
robot:
  model: ur5e
  home: [0, -1.5708, 1.5708, -1.5708, -1.5708, 0]
table: {xyz: [0.45, 0, -0.01], size: [0.9, 1.2, 0.02]}
pieces:
  - piece: V
    start: {xyz: [0.252887608, 0.486718019, 0.015], rpy: [1.5707963267948966, 0.0, 2.456438]}
    goal:  {xyz: [0.375880898, 0.247687663, 0.015], rpy: [3.141592653589793, 0.0, -0.828295]}
  - piece: Z
    start: {xyz: [0.536204414, -0.088835639, 0.015], rpy: [0.0, 0.0, -0.5701316732051035]}
    goal:  {xyz: [0.374061498, 0.205300286, 0.015], rpy: [0.0, -1.5707963267948966, -2.399091326794897]}
  - piece: L
    start: {xyz: [0.407978347, -0.000819702, 0.015], rpy: [3.141592653589793, 0.0, -2.6721749803846895]}
    goal:  {xyz: [0.397984287, 0.267971652, 0.015], rpy: [1.5707963267948966, 0.0, -0.828295]}
  - piece: A
    start: {xyz: [0.479297469, -0.285049866, 0.015], rpy: [1.5707963267948966, 0.0, 0.7010353267948966]}
    goal:  {xyz: [0.438552265, 0.223764874, 0.045], rpy: [3.141592653589793, 0.0, -2.399091326794897]}
  - piece: P
    start: {xyz: [0.177356371, -0.303765791, 0.045], rpy: [3.141592653589793, 0.0, -0.7638906732051036]}
    goal:  {xyz: [0.394345486, 0.183196897, 0.075], rpy: [3.141592653589793, 0.0, 2.3132976535897933]}
  - piece: T
    start: {xyz: [0.213506432, 0.316677246, 0.015], rpy: [3.141592653589793, 0.0, -0.891944]}
    goal:  {xyz: [0.375880898, 0.247687663, 0.075], rpy: [0.0, 1.5707963267948966, -0.828295]}
  - piece: B
    start: {xyz: [0.450771087, -0.424419609, 0.015], rpy: [1.5707963267948966, 0.0, 2.110596653589793]}
    goal:  {xyz: [0.418268276, 0.245868263, 0.075], rpy: [0.0, 0.0, -2.399091326794897]}
