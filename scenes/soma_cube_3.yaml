# Generated scene: the 3x3x3 Soma cube, solution 39 of the 240 distinct ones
# (tools/scenegen/soma_cube.py, canonical order), in one of its symmetric copies,
# built bottom-up in the order the pieces are listed.
# Made by: tools/scenegen/scenegen.py cube --seed 13 --name soma_cube_3 -o FILE (the same arguments give the same file).
#
# Goal structure, layer by layer (one letter per cell; grid x to the right, y up,
# turned by 1.669698 rad about z; cell (0, 0) at x = 0.403641867, y = -0.24885143; pitch 0.03 m):
#   layer 0 (cell centres at z = 0.015):
#     L P P
#     A Z P
#     A A V
#   layer 1 (cell centres at z = 0.045):
#     L Z P
#     B Z V
#     B A V
#   layer 2 (cell centres at z = 0.075):
#     L Z T
#     L T T
#     B B T
scene: 1
name: soma_cube_3
cube: 0.03
robot:
  model: ur5e
  home: [0, -1.5708, 1.5708, -1.5708, -1.5708, 0]
table: {xyz: [0.45, 0, -0.01], size: [0.9, 1.2, 0.02]}
pieces:
  - piece: A
    start: {xyz: [0.390310107, 0.187312371, 0.015], rpy: [0.0, -1.5707963267948966, 0.5110966535897933]}
    goal:  {xyz: [0.403641867, -0.24885143, 0.015], rpy: [0.0, 0.0, 1.669698]}
  - piece: P
    start: {xyz: [0.349248673, 0.445026407, 0.045], rpy: [-1.5707963267948966, 0.0, 1.048439]}
    goal:  {xyz: [0.338010643, -0.195069068, 0.015], rpy: [0.0, 0.0, -1.4718946535897934]}
  - piece: V
    start: {xyz: [0.30881524, 0.074221963, 0.015], rpy: [0.0, -1.5707963267948966, 2.514394]}
    goal:  {xyz: [0.397717436, -0.189144637, 0.045], rpy: [-1.5707963267948966, 0.0, -3.0426909803846898]}
  - piece: Z
    start: {xyz: [0.165835734, -0.308405477, 0.015], rpy: [0.0, 0.0, 0.8678506732051033]}
    goal:  {xyz: [0.370826255, -0.221960249, 0.045], rpy: [-1.5707963267948966, 0.0, -3.0426909803846898]}
  - piece: B
    start: {xyz: [0.171655488, 0.299319183, 0.015], rpy: [1.5707963267948966, 0.0, 2.6512283267948966]}
    goal:  {xyz: [0.403641867, -0.24885143, 0.075], rpy: [0.0, 1.5707963267948966, 0.09890167320510328]}
  - piece: L
    start: {xyz: [0.291074902, -0.411775401, 0.075], rpy: [0.0, 1.5707963267948966, 1.8853916535897934]}
    goal:  {xyz: [0.343935074, -0.254775861, 0.075], rpy: [0.0, 1.5707963267948966, -1.4718946535897934]}
  - piece: T
    start: {xyz: [0.578434616, -0.020475765, 0.015], rpy: [0.0, -1.5707963267948966, -2.641795653589793]}
    goal:  {xyz: [0.36786404, -0.192106853, 0.075], rpy: [3.141592653589793, 0.0, -1.4718946535897934]}
