# hookquad's CAN buses for the torque-safety gateway (docs/can.md): the can:
# section of robot.yaml, kept in its own file (robot.yaml names it: `can: can.yaml`).
# `hycol busplan robot.yaml` prints its bus plan; `hycol generate` writes it
# into the gateway's configuration beside the model tables.
#
# MIT mode (mini-cheetah drivers) on two classic 1 Mbit/s buses, front legs
# on can0 and hind legs on can1, 6 motors each; the host link on a CAN FD
# bus of its own.
buses:
  - {name: can0, bitrate: 1000000, load_budget: 0.8}
  - {name: can1, bitrate: 1000000, load_budget: 0.8}
  - {name: host, bitrate: 1000000, data_bitrate: 5000000, fd: true}
host: {bus: host, command_id: 0x010, state_id: 0x020, telemetry_id: 0x030, rate_hz: 1000, timeout_ms: 5}
# One motor per actuated joint. The joints are driven directly (gear_ratio 1:
# the driver's output is the joint); the gateway clamps every command to the
# URDF's 2.7 N m effort limit, well inside the mini-cheetah's +-18 N m range.
# No rate_hz: every motor of a bus is refreshed as fast as its load budget
# allows.
motors:
  - {joint: FL_HAA, bus: can0, id: 1, protocol: mit, model: mini_cheetah, torque_limit: 2.7}
  - {joint: FL_HFE, bus: can0, id: 2, protocol: mit, model: mini_cheetah, torque_limit: 2.7}
  - {joint: FL_KFE, bus: can0, id: 3, protocol: mit, model: mini_cheetah, torque_limit: 2.7}
  - {joint: FR_HAA, bus: can0, id: 4, protocol: mit, model: mini_cheetah, direction: -1, torque_limit: 2.7}
  - {joint: FR_HFE, bus: can0, id: 5, protocol: mit, model: mini_cheetah, torque_limit: 2.7}
  - {joint: FR_KFE, bus: can0, id: 6, protocol: mit, model: mini_cheetah, torque_limit: 2.7}
  - {joint: HL_HAA, bus: can1, id: 1, protocol: mit, model: mini_cheetah, torque_limit: 2.7}
  - {joint: HL_HFE, bus: can1, id: 2, protocol: mit, model: mini_cheetah, torque_limit: 2.7}
  - {joint: HL_KFE, bus: can1, id: 3, protocol: mit, model: mini_cheetah, torque_limit: 2.7}
  - {joint: HR_HAA, bus: can1, id: 4, protocol: mit, model: mini_cheetah, direction: -1, torque_limit: 2.7}
  - {joint: HR_HFE, bus: can1, id: 5, protocol: mit, model: mini_cheetah, torque_limit: 2.7}
  - {joint: HR_KFE, bus: can1, id: 6, protocol: mit, model: mini_cheetah, torque_limit: 2.7}
timeouts:
  driver_reply_us: 5000  # a joint state older than 5 ms trips the gateway (about 2.6 periods of 1.9 ms)
  host_stream_ms: 5      # no host command for 5 ms (5 host periods): the gateway goes safe
telemetry_hz: 100
safe:
  kd_safe: 0.5           # N m s/rad at the joint: damping in the safe state (kp 0), plus the safety torque
rearm_ticks: 1000        # 100 ms of clean 100 us ticks before leaving the safe state
