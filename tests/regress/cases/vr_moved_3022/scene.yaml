# Generated scene: formation 2's goal structure turned and moved, new starts.
# Made by: tools/scenegen/scenegen.py moved --seed 3022 --name vr_moved_3022 -o FILE (the same arguments give the same file).
#
# Goal structure, layer by layer (one letter per cell; grid x to the right, y up,
# turned by -0.436167 rad about z; cell (0, 0) at x = 0.357942723, y = 0.17830182; pitch 0.03 m):
#   layer 0 (cell centres at z = 0.015):
#     . Z . . .
#     Z Z L B .
#     Z . L L L
#     . . . . .
#   layer 1 (cell centres at z = 0.045):
#     . . B . .
#     V V B B .
#     V . T T T
#     . . . T .
scene: 1
name: vr_moved_3022
cube: 0.03
robot:
  model: ur5e
  home: [0, -1.5708, 1.5708, -1.5708, -1.5708, 0]
table: {xyz: [0.45, 0, -0.01], size: [0.9, 1.2, 0.02]}
pieces:
  - piece: Z
    start: {xyz: [0.159243554, -0.466383186, 0.015], rpy: [0.0, -1.5707963267948966, 0.7212036732051031]}
    goal:  {xyz: [0.383290829, 0.232684478, 0.015], rpy: [3.141592653589793, 0.0, -0.436167]}
  - piece: L
    start: {xyz: [0.222579984, 0.186628529, 0.015], rpy: [1.5707963267948966, 0.0, 1.3735676732051036]}
    goal:  {xyz: [0.424999434, 0.180145043, 0.015], rpy: [0.0, 0.0, -0.436167]}
  - piece: B
    start: {xyz: [0.220864853, -0.308373154, 0.015], rpy: [3.141592653589793, 0.0, 1.7803376535897932]}
    goal:  {xyz: [0.437673487, 0.207336372, 0.045], rpy: [0.0, 0.0, -0.436167]}
  - piece: V
    start: {xyz: [0.367549845, 0.002852696, 0.015], rpy: [1.5707963267948966, 0.0, -3.01687098038469]}
    goal:  {xyz: [0.383290829, 0.232684478, 0.045], rpy: [3.141592653589793, 0.0, -0.436167]}
  - piece: T
    start: {xyz: [0.513828096, 0.001890591, 0.045], rpy: [-1.5707963267948966, 0.0, -1.451367]}
    goal:  {xyz: [0.452190764, 0.16747099, 0.045], rpy: [0.0, 0.0, -2.0069633267948968]}
sequence: [Z, L, B, V, T]
