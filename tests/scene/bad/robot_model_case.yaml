# expect: robot_model_case.yaml:6:10: robot.model: unknown robot model 'UR5e', expected ur3e | ur5e | ur10e | ur16e
scene: 1
name: bad
cube: 0.030
robot:
  model: UR5e
  home: [0, -1.5708, 1.5708, -1.5708, -1.5708, 0]
table: {xyz: [0.45, 0, -0.01], size: [0.9, 1.2, 0.02]}
pieces:
  - piece: L
    start: {xyz: [0.35, -0.30, 0.015], rpy: [0, 0, 0]}
    goal:  {xyz: [0.50, 0.10, 0.015], rpy: [0, 0, 0]}
  - piece: V
    start: {xyz: [0.35, 0.30, 0.015], rpy: [0, 0, 0]}
    goal:  {xyz: [0.50, 0.10, 0.045], rpy: [0, 0, 0]}
sequence: [L, V]
