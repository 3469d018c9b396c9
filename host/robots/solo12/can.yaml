# Solo-12's CAN buses for the torque-safety gateway (docs/can.md): the can:
# section of robot.yaml, kept in its own file (robot.yaml names it: `can: can.yaml`).
# `hycol busplan robot.yaml` prints its bus plan; `hycol generate` writes it
# into the gateway's configuration beside the model tables.
#
# The real Solo-12 has no CAN: its ODRI master board talks SPI to dual-motor
# micro-driver boards. This plan assumes moteus drives (CAN FD, 1 Mbit/s
# nominal, 5 Mbit/s data, as mjbots documents) on two FD buses of 6 motors,
# front legs on can0 and hind legs on can1, and the host link on an FD bus
# of its own.
buses:
  - {name: can0, bitrate: 1000000, data_bitrate: 5000000, fd: true}
  - {name: can1, bitrate: 1000000, data_bitrate: 5000000, fd: true}
  - {name: host, bitrate: 1000000, data_bitrate: 5000000, fd: true}
host: {bus: host, command_id: 0x010, state_id: 0x020, telemetry_id: 0x030, rate_hz: 1000, timeout_ms: 5}
# Solo-12's 9:1 belt transmission is outside the drive (gear_ratio 9: the
# drive reports the rotor). torque_limit is at the joint (robot.yaml's
# safety.torque_limit, 2.7 N m). kp and kd are the drive's, at the rotor:
# 0.125 N m/rad and 0.0025 N m s/rad (servo.pid_position.kp 0.785 N m/rev,
# kd 0.0157 N m s/rev) allow joint gains up to 81 times that, 10.1 N m/rad
# and 0.2 N m s/rad, sent as kp_scale / kd_scale in 0..1.
motors:
  - {joint: FL_HAA, bus: can0, id: 1, protocol: moteus, gear_ratio: 9, kp: 0.125, kd: 0.0025, torque_limit: 2.7}
  - {joint: FL_HFE, bus: can0, id: 2, protocol: moteus, gear_ratio: 9, kp: 0.125, kd: 0.0025, torque_limit: 2.7}
  - {joint: FL_KFE, bus: can0, id: 3, protocol: moteus, gear_ratio: 9, kp: 0.125, kd: 0.0025, torque_limit: 2.7}
  - {joint: FR_HAA, bus: can0, id: 4, protocol: moteus, gear_ratio: 9, kp: 0.125, kd: 0.0025, torque_limit: 2.7}
  - {joint: FR_HFE, bus: can0, id: 5, protocol: moteus, gear_ratio: 9, kp: 0.125, kd: 0.0025, torque_limit: 2.7}
  - {joint: FR_KFE, bus: can0, id: 6, protocol: moteus, gear_ratio: 9, kp: 0.125, kd: 0.0025, torque_limit: 2.7}
  - {joint: HL_HAA, bus: can1, id: 1, protocol: moteus, gear_ratio: 9, kp: 0.125, kd: 0.0025, torque_limit: 2.7}
  - {joint: HL_HFE, bus: can1, id: 2, protocol: moteus, gear_ratio: 9, kp: 0.125, kd: 0.0025, torque_limit: 2.7}
  - {joint: HL_KFE, bus: can1, id: 3, protocol: moteus, gear_ratio: 9, kp: 0.125, kd: 0.0025, torque_limit: 2.7}
  - {joint: HR_HAA, bus: can1, id: 4, protocol: moteus, gear_ratio: 9, kp: 0.125, kd: 0.0025, torque_limit: 2.7}
  - {joint: HR_HFE, bus: can1, id: 5, protocol: moteus, gear_ratio: 9, kp: 0.125, kd: 0.0025, torque_limit: 2.7}
  - {joint: HR_KFE, bus: can1, id: 6, protocol: moteus, gear_ratio: 9, kp: 0.125, kd: 0.0025, torque_limit: 2.7}
timeouts:
  driver_reply_us: 5000  # a joint state older than 5 ms trips the gateway (about 3 periods of 1.7 ms)
  host_stream_ms: 5      # no host command for 5 ms (5 host periods): the gateway goes safe
telemetry_hz: 100
safe:
  damping_fraction: 0.5  # kp and kd scales in the safe state: hold the position, velocity 0, plus the safety torque
rearm_ticks: 1000        # 100 ms of clean 100 us ticks before leaving the safe state
