# End to end on real SocketCAN (label e2e; docs/softboard.md): the soft-board
# and its peers on vcan interfaces inside user-mode Linux
# (boards/linux-vcan/uml-run.sh), where the host kernel has no CAN. Not in the
# sanitizer run: ASan aborts inside user-mode Linux (../shared/NOTES.md); the
# same code runs there in the host tests (test_gateway, test_socketcan).
set(uml "${PROJECT_SOURCE_DIR}/boards/linux-vcan/uml-run.sh")

# e2e.scenario.<NAME>.<MODEL>: tests/e2e/scenario_collision.sh on one
# robot's scenario (a collision without the safety layer, none with it), in
# user-mode Linux on vcan0/vcan1 (FD when the motor buses are) and vcanh.
#   hycol_e2e_scenario(NAME MODEL ROBOT_YAML URDF SCENARIO TIMEOUT [FD] [ENV VAR=VALUE...])
function(hycol_e2e_scenario name model robot urdf scenario timeout)
  cmake_parse_arguments(PARSE_ARGV 6 arg "FD" "" "ENV")
  if(NOT TARGET hycol-pilot OR NOT TARGET hycol_gateway_${model})
    return()
  endif()
  set(motor_buses --vcan vcan0 --vcan vcan1)
  if(arg_FD)
    set(motor_buses --vcan vcan0:fd --vcan vcan1:fd)
  endif()
  set(env "")
  if(arg_ENV)
    set(env env ${arg_ENV})
  endif()
  string(REPLACE "_" "-" out "scenario-${name}-${model}")
  add_test(NAME e2e.scenario.${name}.${model}
    COMMAND "${uml}" ${motor_buses} --vcan vcanh:fd --vcan vcanp:fd -- ${env}
      "${CMAKE_CURRENT_SOURCE_DIR}/scenario_collision.sh" "$<TARGET_FILE_DIR:hycol-softboard>" $<TARGET_FILE:hycol>
      "${robot}" ${model} "${urdf}" "${scenario}" 15000 "${CMAKE_CURRENT_BINARY_DIR}/${out}")
  set_tests_properties(e2e.scenario.${name}.${model} PROPERTIES LABELS e2e TIMEOUT ${timeout})
endfunction()
foreach(robot hookquad solo12)
  if(NOT TARGET hycol_gateway_${robot})
    continue()
  endif()
  set(fd "")
  if(robot STREQUAL "solo12")
    set(fd ":fd") # moteus: CAN FD motor buses
  endif()
  add_test(NAME e2e.softboard.smoke.${robot}
    COMMAND "${uml}" --vcan vcan0${fd} --vcan vcan1${fd} --vcan vcanh:fd --
      "${CMAKE_CURRENT_SOURCE_DIR}/softboard_smoke.sh" $<TARGET_FILE:hycol-softboard> ${robot}
      "${CMAKE_CURRENT_BINARY_DIR}/softboard-smoke-${robot}")
  set_tests_properties(e2e.softboard.smoke.${robot} PROPERTIES LABELS e2e TIMEOUT 300)
endforeach()

# The soft-board with the simulated drives and MuJoCo (hycol-motorsim), on
# the bundled robot (its URDF has primitives only: MuJoCo reads it as it is;
# Solo-12's meshes need the URDF's <mujoco> element, #8's next step).
if(TARGET hycol-motorsim AND TARGET hycol_gateway_hookquad)
  add_test(NAME e2e.motorsim.drives.hookquad
    COMMAND "${uml}" --vcan vcan0 --vcan vcan1 --vcan vcanh:fd --
      "${CMAKE_CURRENT_SOURCE_DIR}/motorsim_drives.sh" $<TARGET_FILE:hycol-softboard> $<TARGET_FILE:hycol-motorsim>
      $<TARGET_FILE:hycol> "${PROJECT_SOURCE_DIR}/host/robots/hookquad/robot.yaml" hookquad "${PROJECT_SOURCE_DIR}/host/robots/hookquad/hookquad.urdf" "${CMAKE_CURRENT_BINARY_DIR}/motorsim-drives-hookquad")
  set_tests_properties(e2e.motorsim.drives.hookquad PROPERTIES LABELS e2e TIMEOUT 300)
endif()

# The whole world: hycol-motorsim, hycol-softboard, hycol-pilot on the
# bundled robot's stand scenario (0.8 s). The tolerance: the joints end
# 0.019 rad from their targets at most (gravity against kp 3 N·m/rad;
# deterministic on the simulated clock), 0.03 allowed.
if(TARGET hycol-pilot AND TARGET hycol_gateway_hookquad)
  add_test(NAME e2e.pilot.stand.hookquad
    COMMAND "${uml}" --vcan vcan0 --vcan vcan1 --vcan vcanh:fd --vcan vcanp:fd --
      "${CMAKE_CURRENT_SOURCE_DIR}/pilot_tracks.sh" "$<TARGET_FILE_DIR:hycol-softboard>" hookquad
      "${PROJECT_SOURCE_DIR}/host/robots/hookquad/hookquad.urdf"
      "${PROJECT_SOURCE_DIR}/host/robots/hookquad/scenarios/stand.yaml" 8000 0.03
      "${CMAKE_CURRENT_BINARY_DIR}/pilot-stand-hookquad")
  set_tests_properties(e2e.pilot.stand.hookquad PROPERTIES LABELS e2e TIMEOUT 300)
endif()

# The bundled robot's crossing legs (host/robots/hookquad/scenarios/
# crossing_legs.yaml, 1.5 s): a mesh collision without the safety layer, none
# with it (#8's goal, the paper's leg-to-leg experiment).
set(hookquad "${PROJECT_SOURCE_DIR}/host/robots/hookquad")
hycol_e2e_scenario(crossing_legs hookquad "${hookquad}/robot.yaml" "${hookquad}/hookquad.urdf"
  "${hookquad}/scenarios/crossing_legs.yaml" 600)

# Losses on vcan: a drive (HAA of the front right leg, joint 3) that stops
# answering and a controller that falls silent, each at 0.4 s of the stand
# scenario: SAFE within the timeout, the other drives damping, no collision.
if(TARGET hycol-pilot AND TARGET hycol_gateway_hookquad)
  add_test(NAME e2e.loss.hookquad
    COMMAND "${uml}" --vcan vcan0 --vcan vcan1 --vcan vcanh:fd --vcan vcanp:fd --
      "${CMAKE_CURRENT_SOURCE_DIR}/loss.sh" "$<TARGET_FILE_DIR:hycol-softboard>" $<TARGET_FILE:hycol>
      "${PROJECT_SOURCE_DIR}/host/robots/hookquad/robot.yaml" hookquad
      "${PROJECT_SOURCE_DIR}/host/robots/hookquad/hookquad.urdf"
      "${PROJECT_SOURCE_DIR}/host/robots/hookquad/scenarios/stand.yaml" 3
      "${CMAKE_CURRENT_BINARY_DIR}/loss-hookquad")
  set_tests_properties(e2e.loss.hookquad PROPERTIES LABELS e2e TIMEOUT 600)
endif()

# The bundled robot's hook shoulder (host/robots/hookquad/scenarios/
# hook_shoulder.yaml): the front-left upper leg swung back and in until its
# hook tooth catches on the body, a joint-space pair. The same assertions as
# the crossing legs.
hycol_e2e_scenario(hook_shoulder hookquad "${hookquad}/robot.yaml" "${hookquad}/hookquad.urdf"
  "${hookquad}/scenarios/hook_shoulder.yaml" 600)

# Solo-12's front feet crossing (host/robots/solo12/scenarios/
# crossing_feet.yaml): MuJoCo on the shared meshes, contacts between the legs
# only (--no-contact base_link: the hulls of base and upper legs overlap at
# rest); the truth is FCL on the meshes.
set(solo12_urdf "${HYCOL_SHARED_DIR}/robots/example-robot-data/robots/solo_description/robots/solo12.urdf")
hycol_e2e_scenario(crossing_feet solo12 "${PROJECT_SOURCE_DIR}/host/robots/solo12/robot.yaml" "${solo12_urdf}"
  "${PROJECT_SOURCE_DIR}/host/robots/solo12/scenarios/crossing_feet.yaml" 900 FD
  ENV "MOTORSIM_ARGS=--package-path example-robot-data=${HYCOL_SHARED_DIR}/robots/example-robot-data --no-contact base_link")

# Losses on Solo-12 while its front feet move towards each other (the
# crossing feet at 0.4 s): a drive (FR_HAA, joint 3, one of the two crossing)
# and the controller. SAFE within the timeout, the others damping, no collision.
if(TARGET hycol-pilot AND TARGET hycol_gateway_solo12)
  add_test(NAME e2e.loss.solo12
    COMMAND "${uml}" --vcan vcan0:fd --vcan vcan1:fd --vcan vcanh:fd --vcan vcanp:fd --
      env "MOTORSIM_ARGS=--package-path example-robot-data=${HYCOL_SHARED_DIR}/robots/example-robot-data --no-contact base_link"
      "${CMAKE_CURRENT_SOURCE_DIR}/loss.sh" "$<TARGET_FILE_DIR:hycol-softboard>" $<TARGET_FILE:hycol>
      "${PROJECT_SOURCE_DIR}/host/robots/solo12/robot.yaml" solo12 "${solo12_urdf}"
      "${PROJECT_SOURCE_DIR}/host/robots/solo12/scenarios/crossing_feet.yaml" 3
      "${CMAKE_CURRENT_BINARY_DIR}/loss-solo12")
  set_tests_properties(e2e.loss.solo12 PROPERTIES LABELS e2e TIMEOUT 600)
endif()

# Solo-12's upper leg swung into the body (host/robots/solo12/scenarios/
# shoulder_into_body.yaml): the joint-space pair FL_UPPER_LEG|base_link.
hycol_e2e_scenario(shoulder_into_body solo12 "${PROJECT_SOURCE_DIR}/host/robots/solo12/robot.yaml" "${solo12_urdf}"
  "${PROJECT_SOURCE_DIR}/host/robots/solo12/scenarios/shoulder_into_body.yaml" 900 FD
  ENV "MOTORSIM_ARGS=--package-path example-robot-data=${HYCOL_SHARED_DIR}/robots/example-robot-data --no-contact base_link")


# e2e-qemu (docs/qemu-slcan.md): the same worlds against the gateway's ARM
# binary under QEMU (mps2-an386, Cortex-M4F), its buses on UARTs speaking
# SLCAN: Linux's slcan (classic frames) for the motor buses, so the robot
# with MIT (classic) buses, the bundled one. The image comes from the
# cortex-m4f build (boards/qemu-mps2/check.sh builds it before ./run test
# runs these); a missing image fails the test. Select with -L '^e2e-qemu$'
# (and the soft-board's with -L '^e2e$': -L takes a regular expression).
set(HYCOL_QEMU_GATEWAY_DIR "${PROJECT_SOURCE_DIR}/build/m4f/boards/qemu-mps2/gateway" CACHE PATH
    "Folder of the cortex-m4f build's hycol-qemu-gateway-<robot>.elf (the e2e-qemu tests)")
if(TARGET hycol-qemu-link AND TARGET hycol-serial-exec AND TARGET hycol_gateway_hookquad)
  function(hycol_e2e_qemu name timeout script)
    add_test(NAME e2e-qemu.${name}.hookquad
      COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/qemu_run.sh" "${HYCOL_QEMU_GATEWAY_DIR}/hycol-qemu-gateway-hookquad.elf"
        $<TARGET_FILE:hycol-serial-exec> "${CMAKE_CURRENT_BINARY_DIR}/qemu-${name}-hookquad"
        --vcan vcan0 --vcan vcan1 --vcan vcanh:fd --vcan vcanp:fd -- env BOARD=qemu "${script}" ${ARGN})
    set_tests_properties(e2e-qemu.${name}.hookquad PROPERTIES LABELS e2e-qemu TIMEOUT ${timeout})
  endfunction()
  # Linux's slcan.ko on UART0 against the board: one frame each way per
  # tick (more stalls slcan.ko under user-mode Linux, docs/qemu-slcan.md).
  add_test(NAME e2e-qemu.slcan.hookquad
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/qemu_run.sh" "${HYCOL_QEMU_GATEWAY_DIR}/hycol-qemu-gateway-hookquad.elf"
      $<TARGET_FILE:hycol-serial-exec> "${CMAKE_CURRENT_BINARY_DIR}/qemu-slcan-hookquad" --slcan ttyS0:slcan0 --
      "${CMAKE_CURRENT_SOURCE_DIR}/qemu_slcan_smoke.sh" "001#0102030405" "${CMAKE_CURRENT_BINARY_DIR}/qemu-slcan-hookquad")
  set_tests_properties(e2e-qemu.slcan.hookquad PROPERTIES LABELS e2e-qemu TIMEOUT 300)
  hycol_e2e_qemu(scenario.crossing_legs 1200 "${CMAKE_CURRENT_SOURCE_DIR}/scenario_collision.sh"
    "$<TARGET_FILE_DIR:hycol-softboard>" $<TARGET_FILE:hycol> "${hookquad}/robot.yaml" hookquad
    "${hookquad}/hookquad.urdf" "${hookquad}/scenarios/crossing_legs.yaml" 15000
    "${CMAKE_CURRENT_BINARY_DIR}/qemu-scenario-crossing-legs-hookquad/world")
  hycol_e2e_qemu(scenario.hook_shoulder 1200 "${CMAKE_CURRENT_SOURCE_DIR}/scenario_collision.sh"
    "$<TARGET_FILE_DIR:hycol-softboard>" $<TARGET_FILE:hycol> "${hookquad}/robot.yaml" hookquad
    "${hookquad}/hookquad.urdf" "${hookquad}/scenarios/hook_shoulder.yaml" 15000
    "${CMAKE_CURRENT_BINARY_DIR}/qemu-scenario-hook-shoulder-hookquad/world")
  hycol_e2e_qemu(loss 1200 "${CMAKE_CURRENT_SOURCE_DIR}/loss.sh"
    "$<TARGET_FILE_DIR:hycol-softboard>" $<TARGET_FILE:hycol> "${hookquad}/robot.yaml" hookquad
    "${hookquad}/hookquad.urdf" "${hookquad}/scenarios/stand.yaml" 3
    "${CMAKE_CURRENT_BINARY_DIR}/qemu-loss-hookquad/world")
endif()
