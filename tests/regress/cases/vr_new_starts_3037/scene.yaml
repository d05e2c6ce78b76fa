# Generated scene: formation 5's goal structure in place, new starts.
# Made by: tools/scenegen/scenegen.py new-starts --seed 3037 --name vr_new_starts_3037 -o FILE (the same arguments give the same file).
#
# Goal structure, layer by layer (one letter per cell; grid x to the right, y up,
# turned by 0 rad about z; cell (0, 0) at x = 0.37, y = -0.06; pitch 0.03 m):
#   layer 0 (cell centres at z = 0.015):
#     . . Z . B B
#     . . Z Z B T
#     . L P Z T T
#     . L L L A T
#   layer 1 (cell centres at z = 0.045):
#     . . . . . B
#     . . . . . .
#     . V P P . A
#     V V P . A A
scene: 1
name: vr_new_starts_3037
cube: 0.03
robot:
  model: ur5e
  home: [0, -1.5708, 1.5708, -1.5708, -1.5708, 0]
table: {xyz: [0.45, 0, -0.01], size: [0.9, 1.2, 0.02]}
pieces:
  - piece: L
    start: {xyz: [0.376913192, 0.497389251, 0.015], rpy: [3.141592653589793, 0.0, -1.1244836732051033]}
    goal:  {xyz: [0.4, -0.06, 0.015], rpy: [0.0, 0.0, 0.0]}
  - piece: Z
    start: {xyz: [0.131072244, 0.389054884, 0.015], rpy: [3.141592653589793, 0.0, -0.4258266732051034]}
    goal:  {xyz: [0.43, 0, 0.015], rpy: [0.0, 0.0, 0.0]}
  - piece: T
    start: {xyz: [0.364059316, 0.306923637, 0.045], rpy: [0.0, 1.5707963267948966, 2.1392363267948964]}
    goal:  {xyz: [0.52, -0.03, 0.015], rpy: [3.141592653589793, 0.0, 3.141592653589793]}
  - piece: B
    start: {xyz: [0.383683812, -0.355010916, 0.045], rpy: [0.0, 1.5707963267948966, 3.086923653589793]}
    goal:  {xyz: [0.49, 0.03, 0.015], rpy: [3.141592653589793, 0.0, 0.0]}
  - piece: P
    start: {xyz: [0.171273991, -0.37857507, 0.045], rpy: [3.141592653589793, 0.0, 2.4634359803846895]}
    goal:  {xyz: [0.43, -0.03, 0.045], rpy: [3.141592653589793, 0.0, 0.0]}
  - piece: V
    start: {xyz: [0.427655879, 0.139347752, 0.015], rpy: [1.5707963267948966, 0.0, 0.708979]}
    goal:  {xyz: [0.4, -0.06, 0.045], rpy: [3.141592653589793, 0.0, 3.141592653589793]}
  - piece: A
    start: {xyz: [0.454032041, -0.200588066, 0.015], rpy: [0.0, 0.0, 1.055859]}
    goal:  {xyz: [0.52, -0.06, 0.045], rpy: [3.141592653589793, 0.0, 3.141592653589793]}
sequence: [L, Z, T, B, P, V, A]
