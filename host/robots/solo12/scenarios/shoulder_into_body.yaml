# Solo-12: the front-left leg raised sideways (FL_HAA 1.5 rad), then swung
# back by its hip (FL_HFE to -2.2 rad) until the upper leg meets the body:
# the joint-space pair FL_UPPER_LEG|base_link (a [4,10,10,1] network over
# FL_HAA and FL_HFE), the paper's shoulder case (Fig. 9). Without the safety
# layer the upper leg goes into the body; with it, it stops short.
# The condition (docs/softboard.md): a joint-space pair's torque is
# ke · (d0 − d) · |∇d|, about 0.4 N·m as the model's distance reaches 0
# (Solo-12's ke 2 N·m/rad, d0 0.2 rad), against the drives' PD pull of
# kp · remaining error ≈ 0.6 N·m/rad × ~0.3 rad = 0.18 N·m. Measured at
# kp 1: the layer still holds, 0.9 mm from the body (model distance 0.04 rad).
# Joints in actuated order: FL_HAA FL_HFE FL_KFE FR_HAA FR_HFE FR_KFE HL_HAA HL_HFE HL_KFE HR_HAA HR_HFE HR_KFE.
rate_hz: 1000
kp: 0.6     # N·m/rad at the joint
kd: 0.02    # N·m·s/rad
waypoints:
  - {t: 0.0, q: [0, 0, 0,  0, 0, 0,  0, 0, 0,  0, 0, 0]}
  - {t: 0.1, q: [0, 0, 0,  0, 0, 0,  0, 0, 0,  0, 0, 0]}
  - {t: 0.5, q: [1.5, 0, 0,  0, 0, 0,  0, 0, 0,  0, 0, 0]}
  - {t: 1.3, q: [1.5, -2.2, 0,  0, 0, 0,  0, 0, 0,  0, 0, 0]}
