# Generated scene: the 3x3x3 Soma cube, solution 187 of the 240 distinct ones
# (tools/scenegen/soma_cube.py, canonical order), in one of its symmetric copies,
# built bottom-up in the order the pieces are listed.
# Made by: tools/scenegen/scenegen.py cube --seed 11 --name soma_cube_2 -o FILE (the same arguments give the same file).
#
# Goal structure, layer by layer (one letter per cell; grid x to the right, y up,
# turned by 0.717234 rad about z; cell (0, 0) at x = 0.406691806, y = -0.360920326; pitch 0.03 m):
#   layer 0 (cell centres at z = 0.015):
#     L L L
#     Z A L
#     Z V V
#   layer 1 (cell centres at z = 0.045):
#     Z T A
#     Z A A
#     B V P
#   layer 2 (cell centres at z = 0.075):
#     T T T
#     B B P
#     B P P
scene: 1
name: soma_cube_2
cube: 0.03
robot:
  model: ur5e
  home: [0, -1.5708, 1.5708, -1.5708, -1.5708, 0]
table: {xyz: [0.45, 0, -0.01], size: [0.9, 1.2, 0.02]}
pieces:
  - piece: V
    start: {xyz: [0.322738764, 0.305632151, 0.015], rpy: [1.5707963267948966, 0.0, 2.8469946535897934]}
    goal:  {xyz: [0.429300607, -0.341201247, 0.015], rpy: [1.5707963267948966, 0.0, 0.717234]}
  - piece: L
    start: {xyz: [0.475655352, 0.055396269, 0.015], rpy: [0.0, 0.0, 0.1609783267948966]}
    goal:  {xyz: [0.412471249, -0.276264564, 0.015], rpy: [0.0, 0.0, -2.424358653589793]}
  - piece: Z
    start: {xyz: [0.315537794, 0.133032921, 0.015], rpy: [0.0, -1.5707963267948966, -2.9258619803846897]}
    goal:  {xyz: [0.386972726, -0.338311525, 0.045], rpy: [0.0, 1.5707963267948966, 0.717234]}
  - piece: A
    start: {xyz: [0.557739315, -0.125165649, 0.015], rpy: [0.0, 0.0, 0.7387266732051033]}
    goal:  {xyz: [0.432190329, -0.298873366, 0.045], rpy: [3.141592653589793, 0.0, -2.424358653589793]}
  - piece: B
    start: {xyz: [0.249473197, -0.461712358, 0.015], rpy: [0.0, -1.5707963267948966, -2.6806329803846896]}
    goal:  {xyz: [0.386972726, -0.338311525, 0.075], rpy: [0.0, 0.0, -0.8535623267948965]}
  - piece: P
    start: {xyz: [0.160333546, 0.307397709, 0.045], rpy: [3.141592653589793, 0.0, 2.382538653589793]}
    goal:  {xyz: [0.451909408, -0.321482167, 0.075], rpy: [3.141592653589793, 0.0, -2.424358653589793]}
  - piece: T
    start: {xyz: [0.359632765, -0.179539291, 0.015], rpy: [0.0, -1.5707963267948966, 1.9513919803846898]}
    goal:  {xyz: [0.389862448, -0.295983644, 0.075], rpy: [0.0, 1.5707963267948966, -0.8535623267948965]}
