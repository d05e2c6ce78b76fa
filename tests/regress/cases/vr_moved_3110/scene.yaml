# Generated scene: formation 5's goal structure turned and moved, new starts.
# Made by: tools/scenegen/scenegen.py moved --seed 3110 --name vr_moved_3110 -o FILE (the same arguments give the same file).
#
# Goal structure, layer by layer (one letter per cell; grid x to the right, y up,
# turned by 0.817005 rad about z; cell (0, 0) at x = 0.395165497, y = -0.18266942; pitch 0.03 m):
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
name: vr_moved_3110
cube: 0.03
robot:
  model: ur5e
  home: [0, -1.5708, 1.5708, -1.5708, -1.5708, 0]
table: {xyz: [0.45, 0, -0.01], size: [0.9, 1.2, 0.02]}
pieces:
  - piece: L
    start: {xyz: [0.285500623, -0.484939066, 0.015], rpy: [1.5707963267948966, 0.0, 1.7631163267948966]}
    goal:  {xyz: [0.415697734, -0.160796441, 0.015], rpy: [0.0, 0.0, 0.817005]}
  - piece: Z
    start: {xyz: [0.403820061, -0.346407988, 0.015], rpy: [3.141592653589793, 0.0, -0.4255113267948965]}
    goal:  {xyz: [0.392484014, -0.097858987, 0.015], rpy: [0.0, 0.0, 0.817005]}
  - piece: T
    start: {xyz: [0.263803497, 0.320001295, 0.045], rpy: [0.0, 1.5707963267948966, 2.396048]}
    goal:  {xyz: [0.475953707, -0.052772287, 0.015], rpy: [3.141592653589793, 0.0, -2.324587653589793]}
  - piece: B
    start: {xyz: [0.467749312, 0.190408635, 0.015], rpy: [3.141592653589793, 0.0, -2.460223653589793]}
    goal:  {xyz: [0.411675511, -0.033580791, 0.015], rpy: [3.141592653589793, 0.0, 0.817005]}
  - piece: P
    start: {xyz: [0.122048895, -0.502415043, 0.015], rpy: [0.0, 0.0, 0.51848]}
    goal:  {xyz: [0.414356993, -0.118391225, 0.045], rpy: [3.141592653589793, 0.0, 0.817005]}
  - piece: V
    start: {xyz: [0.417109545, 0.383622061, 0.015], rpy: [0.0, -1.5707963267948966, 2.5895959803846895]}
    goal:  {xyz: [0.415697734, -0.160796441, 0.045], rpy: [3.141592653589793, 0.0, -2.324587653589793]}
  - piece: A
    start: {xyz: [0.246135784, -0.230501533, 0.015], rpy: [0.0, -1.5707963267948966, -0.013776653589793087]}
    goal:  {xyz: [0.497826686, -0.073304525, 0.045], rpy: [3.141592653589793, 0.0, -2.324587653589793]}
sequence: [L, Z, T, B, P, V, A]
