# Generated scene: formation 5's goal structure in place, new starts.
# Made by: tools/scenegen/scenegen.py new-starts --seed 3017 --name vr_new_starts_3017 -o FILE (the same arguments give the same file).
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
name: vr_new_starts_3017
cube: 0.03
robot:
  model: ur5e
  home: [0, -1.5708, 1.5708, -1.5708, -1.5708, 0]
table: {xyz: [0.45, 0, -0.01], size: [0.9, 1.2, 0.02]}
pieces:
  - piece: L
    start: {xyz: [0.142673338, 0.451894533, 0.015], rpy: [3.141592653589793, 0.0, -1.092138]}
    goal:  {xyz: [0.4, -0.06, 0.015], rpy: [0.0, 0.0, 0.0]}
  - piece: Z
    start: {xyz: [0.522166307, 0.260097316, 0.015], rpy: [0.0, 0.0, -0.945743]}
    goal:  {xyz: [0.43, 0, 0.015], rpy: [0.0, 0.0, 0.0]}
  - piece: T
    start: {xyz: [0.176097552, -0.31094186, 0.015], rpy: [0.0, 0.0, -1.8574626535897933]}
    goal:  {xyz: [0.52, -0.03, 0.015], rpy: [3.141592653589793, 0.0, 3.141592653589793]}
  - piece: B
    start: {xyz: [0.42832002, -0.191553351, 0.015], rpy: [0.0, -1.5707963267948966, -0.7517203267948965]}
    goal:  {xyz: [0.49, 0.03, 0.015], rpy: [3.141592653589793, 0.0, 0.0]}
  - piece: P
    start: {xyz: [0.280541229, -0.470455693, 0.045], rpy: [-1.5707963267948966, 0.0, 2.692636653589793]}
    goal:  {xyz: [0.43, -0.03, 0.045], rpy: [3.141592653589793, 0.0, 0.0]}
  - piece: V
    start: {xyz: [0.41402867, -0.381196505, 0.015], rpy: [1.5707963267948966, 0.0, -2.539985]}
    goal:  {xyz: [0.4, -0.06, 0.045], rpy: [3.141592653589793, 0.0, 3.141592653589793]}
  - piece: A
    start: {xyz: [0.31514261, 0.221854389, 0.015], rpy: [0.0, 0.0, 2.752614]}
    goal:  {xyz: [0.52, -0.06, 0.045], rpy: [3.141592653589793, 0.0, 3.141592653589793]}
sequence: [L, Z, T, B, P, V, A]
