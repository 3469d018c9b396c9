# hookquad: the front-left and hind-left legs driven across each other (the
# configuration of `./run demo`'s "crossed" collide: FL_HFE 1.2, FL_KFE -1.0,
# HL_HFE -1.3, HL_KFE 1.9), as in the paper's leg-to-leg experiments: without
# the safety layer the lower legs collide; with it they stop short.
# The condition (docs/softboard.md): the layer's torque is additive and
# limited to the joints' 2.7 N·m, so it stops only a pull weaker than what is
# left of it: here the drives' PD pull at the contact, kp · remaining error
# ≈ 1 N·m/rad × ~0.6 rad, is well below 2.7 N·m.
# Joints in actuated order: FL_HAA FL_HFE FL_KFE FR_HAA FR_HFE FR_KFE HL_HAA HL_HFE HL_KFE HR_HAA HR_HFE HR_KFE.
rate_hz: 1000
kp: 1.0     # N·m/rad at the joint
kd: 0.05    # N·m·s/rad
waypoints:
  - {t: 0.0, q: [0, 0, 0,  0, 0, 0,  0, 0, 0,  0, 0, 0]}
  - {t: 0.2, q: [0, 0, 0,  0, 0, 0,  0, 0, 0,  0, 0, 0]}
  - {t: 1.2, q: [0, 1.2, -1.0,  0, 0, 0,  0, -1.3, 1.9,  0, 0, 0]}
