# Solo-12: the two front feet driven across each other by their HAA joints
# (the paper's Fig. 8, capsule pair FL_LOWER_LEG|FR_LOWER_LEG): without the
# safety layer the lower legs collide; with it they stop short.
# The condition (docs/softboard.md): the layer's torque is additive and
# limited to the joints' 2.7 N·m; the drives' PD pull at the contact,
# kp · remaining error ≈ 1 N·m/rad × ~0.3 rad, is well below it. (kp is also
# bounded by the drives': 1.6 N·m/rad at the joint is a kp scale of 1.)
# Joints in actuated order: FL_HAA FL_HFE FL_KFE FR_HAA FR_HFE FR_KFE HL_HAA HL_HFE HL_KFE HR_HAA HR_HFE HR_KFE.
rate_hz: 1000
kp: 1.0     # N·m/rad at the joint
kd: 0.02    # N·m·s/rad
waypoints:
  - {t: 0.0, q: [0, 0, 0,  0, 0, 0,  0, 0, 0,  0, 0, 0]}
  - {t: 0.2, q: [0, 0, 0,  0, 0, 0,  0, 0, 0,  0, 0, 0]}
  - {t: 1.2, q: [-0.7, 0, 0,  0.7, 0, 0,  0, 0, 0,  0, 0, 0]}
