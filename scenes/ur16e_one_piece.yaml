# One piece of ur16e_formation1.yaml (P, no re-grasp, 15 plan segments) for the
# UR16e: short enough to replay over vcan in the TCG VM in ~2.5 min
# (make hil SCENE=scenes/ur16e_one_piece.yaml PLAN=...), where the whole
# formation takes over an hour. P stands on its side at the start and lies
# flat in layer 0 at its goal (x = 0.42, y = 0.03).
scene: 1
name: ur16e_one_piece
cube: 0.030
robot:
  model: ur16e
  home: [0, -1.5708, 1.5708, -1.5708, -1.5708, 0]
table: {xyz: [0.45, 0, -0.01], size: [0.9, 1.2, 0.02]}
pieces:
  - piece: P
    start: {xyz: [0.171, -0.47, 0.045], rpy: [0, 1.5707963267948966, -0.5]}
    goal:  {xyz: [0.42, 0.03, 0.015], rpy: [0, 0, 1.5707963267948966]}
