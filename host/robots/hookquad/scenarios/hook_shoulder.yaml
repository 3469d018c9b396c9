# hookquad: the front-left upper leg swung back and in (FL_HAA to -0.6,
# FL_HFE to -2.3 rad) until the hook tooth on its ball catches on the body's
# left rail, as in the paper's shoulder experiment (the upper leg driven into
# the body): a joint-space pair (FL_UPPER_LEG|base_link over FL_HAA and
# FL_HFE, a [4,10,10,1] network). `hycol collide` puts the first contact
# about 70 % of the way (FL_HAA -0.42, FL_HFE -1.61); without the safety
# layer the tooth digs into the rail, with it the leg stops short.
# The condition (docs/softboard.md): the layer's torque is additive, and for
# a joint-space pair it is ke·(d0 - d)·|∇d| (robot.yaml: ke 2 N·m/rad, d0
# 0.2 rad), at most about 0.4 N·m when the model's distance reaches 0: it
# stops only a pull weaker than that. Here the drives' PD pull, kp ·
# remaining error ≈ 0.3 N·m/rad × ~1 rad ≈ 0.3 N·m, is; at kp 1 (0.75 N·m)
# the leg goes through (measured: the model distance -0.05 rad, the meshes
# colliding). MuJoCo's contacts stay on (hookquad's primitives are faithful).
# Joints in actuated order: FL_HAA FL_HFE FL_KFE FR_HAA FR_HFE FR_KFE HL_HAA HL_HFE HL_KFE HR_HAA HR_HFE HR_KFE.
rate_hz: 1000
kp: 0.3     # N·m/rad at the joint
kd: 0.02    # N·m·s/rad
waypoints:
  - {t: 0.0, q: [0, 0, 0,  0, 0, 0,  0, 0, 0,  0, 0, 0]}
  - {t: 0.2, q: [0, 0, 0,  0, 0, 0,  0, 0, 0,  0, 0, 0]}
  - {t: 1.2, q: [-0.6, -2.3, 0,  0, 0, 0,  0, 0, 0,  0, 0, 0]}
