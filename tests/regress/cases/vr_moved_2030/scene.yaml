# Generated scene: formation 1's goal structure turned and moved, new starts.
# Made by: tools/scenegen/scenegen.py moved --seed 2030 --name vr_moved_2030 -o FILE (the same arguments give the same file).
#
# Goal structure, layer by layer (one letter per cell; grid x to the right, y up,
# turned by -0.319771 rad about z; cell (0, 0) at x = 0.393071321, y = -0.202852287; pitch 0.03 m):
#   layer 0 (cell centres at z = 0.015):
#     . P . .
#     P P . .
#     . L L L
#     . L V V
#     . . . V
#   layer 1 (cell centres at z = 0.045):
#     . . . .
#     . P . .
#     . . T .
#     . T T T
#     . . . .
scene: 1
name: vr_moved_2030
cube: 0.03
robot:
  model: ur5e
  home: [0, -1.5708, 1.5708, -1.5708, -1.5708, 0]
table: {xyz: [0.45, 0, -0.01], size: [0.9, 1.2, 0.02]}
pieces:
  - piece: L
    start: {xyz: [0.237061737, 0.196712192, 0.075], rpy: [0.0, 1.5707963267948966, -2.86654398038469]}
    goal:  {xyz: [0.440411495, -0.155324317, 0.015], rpy: [3.141592653589793, 0.0, -0.319771]}
  - piece: V
    start: {xyz: [0.164236353, -0.528847249, 0.015], rpy: [3.141592653589793, 0.0, 1.8886223267948967]}
    goal:  {xyz: [0.487939465, -0.20266449, 0.015], rpy: [0.0, 0.0, 2.8218216535897933]}
  - piece: T
    start: {xyz: [0.566911451, 0.252443748, 0.045], rpy: [1.5707963267948966, 0.0, 2.3236339803846895]}
    goal:  {xyz: [0.459460243, -0.193234015, 0.045], rpy: [3.141592653589793, 0.0, 1.2510253267948965]}
  - piece: P
    start: {xyz: [0.322439134, 0.365406592, 0.015], rpy: [0.0, -1.5707963267948966, -1.85742798038469]}
    goal:  {xyz: [0.44984197, -0.126845094, 0.015], rpy: [1.5707963267948966, 0.0, 2.8218216535897933]}
sequence: [L, V, T, P]
