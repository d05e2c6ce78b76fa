# Generated scene: formation 3's goal structure turned and moved, new starts.
# Made by: tools/scenegen/scenegen.py moved --seed 3006 --name vr_moved_3006 -o FILE (the same arguments give the same file).
#
# Goal structure, layer by layer (one letter per cell; grid x to the right, y up,
# turned by -2.346439 rad about z; cell (0, 0) at x = 0.27888146, y = -0.264773735; pitch 0.03 m):
#   layer 0 (cell centres at z = 0.015):
#     T . . .
#     T T P P
#     T B B P
#     . B . .
#   layer 1 (cell centres at z = 0.045):
#     V . . .
#     V V . P
#     . . B .
#     . . . .
scene: 1
name: vr_moved_3006
cube: 0.03
robot:
  model: ur5e
  home: [0, -1.5708, 1.5708, -1.5708, -1.5708, 0]
table: {xyz: [0.45, 0, -0.01], size: [0.9, 1.2, 0.02]}
pieces:
  - piece: T
    start: {xyz: [0.222182396, 0.24918697, 0.045], rpy: [-1.5707963267948966, 0.0, -1.4079166535897933]}
    goal:  {xyz: [0.321719732, -0.306784239, 0.015], rpy: [0.0, 0.0, -2.346439]}
  - piece: P
    start: {xyz: [0.489660407, -0.294494559, 0.015], rpy: [0.0, -1.5707963267948966, -0.8392233267948965]}
    goal:  {xyz: [0.258703976, -0.371041647, 0.015], rpy: [0.0, 0.0, 0.7951536535897931]}
  - piece: V
    start: {xyz: [0.2810961, -0.152648223, 0.015], rpy: [0.0, -1.5707963267948966, -2.2405349803846897]}
    goal:  {xyz: [0.321719732, -0.306784239, 0.045], rpy: [0.0, 0.0, -2.346439]}
  - piece: B
    start: {xyz: [0.371153602, 0.183907662, 0.015], rpy: [0.0, -1.5707963267948966, -0.7349553267948966]}
    goal:  {xyz: [0.279295344, -0.307198123, 0.015], rpy: [3.141592653589793, 0.0, -2.346439]}
