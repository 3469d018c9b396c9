# hookquad: arm at rest, then bend every knee and hip a little and hold: a
# pose away from every collision (the tracking check of the soft-board's
# end-to-end test, tests/e2e/pilot_tracks.sh). Joints in actuated order:
# FL_HAA FL_HFE FL_KFE FR_HAA FR_HFE FR_KFE HL_HAA HL_HFE HL_KFE HR_HAA HR_HFE HR_KFE.
rate_hz: 1000
kp: 3.0     # N·m/rad at the joint
kd: 0.05    # N·m·s/rad
waypoints:
  - {t: 0.0, q: [0, 0, 0,  0, 0, 0,  0, 0, 0,  0, 0, 0]}
  - {t: 0.2, q: [0, 0, 0,  0, 0, 0,  0, 0, 0,  0, 0, 0]}
  - {t: 0.6, q: [0, 0.3, -0.5,  0, 0.3, -0.5,  0, -0.3, 0.5,  0, -0.3, 0.5]}
