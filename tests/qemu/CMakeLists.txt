# Golden-vector tests of the firmware model library on Cortex-M under QEMU
# (docs/cortex-m.md).
#
# Host build: hycol-fw-golden, the generator of the golden vectors (the host
#   build of the firmware library + every generated model).
# Cross build (cortex-m4f / cortex-m3): per generated model a runner ELF
#   (golden_runner.c + HYCOL_GOLDEN_DIR/golden_<name>.c) run by ctest under
#   QEMU (label qemu), and size probes reported by ctest (label size).

# ---------------------------------------------------------------- models
include(HycolGenerated)
hycol_generated_models(hycol_golden_models)

# The fixed-point loop's golden run (gateway_golden.c) sweeps the legs to a
# pose within d0 of a pair and back: the bundled robot's left legs crossed,
# Solo-12's front left upper leg into the body (its shoulder scenario's
# end); other robots take the first.
set(hycol_golden_pose_hookquad "0.0f,1.2f,-1.0f,0.3f,0.6f,-1.2f,0.0f,-1.3f,1.9f,0.3f,0.6f,-1.2f")
set(hycol_golden_pose_solo12 "1.5f,-2.2f,0.0f")

# ------------------------------------------------------------------ host
if(NOT CMAKE_CROSSCOMPILING)
  # Errors of libm and of the float path's sincos/tanh (hycol/fast_math_f32.h).
  add_executable(hycol-fw-mathbench EXCLUDE_FROM_ALL math_bench.c "${PROJECT_SOURCE_DIR}/firmware/src/fast_math_f32.c")
  set_target_properties(hycol-fw-mathbench PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_compile_options(hycol-fw-mathbench PRIVATE -Wall -Wextra)
  target_include_directories(hycol-fw-mathbench PRIVATE "${PROJECT_SOURCE_DIR}/firmware/include")
  target_link_libraries(hycol-fw-mathbench PRIVATE m)
  set(includes "")
  set(entries "")
  set(targets "")
  foreach(name IN LISTS hycol_golden_models)
    string(APPEND includes "#include \"hycol_model_${name}.h\"\n")
    string(APPEND entries " X(${name}, &hycol_${name}_info, &hycol_${name}_f32, &hycol_${name}_q)")
    list(APPEND targets hycol_model_${name})
  endforeach()
  file(CONFIGURE OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/golden_models.h" CONTENT
"/* Written by tests/qemu/CMakeLists.txt: the generated models linked into hycol-fw-golden. */
#ifndef HYCOL_GOLDEN_MODELS_H
#define HYCOL_GOLDEN_MODELS_H
@includes@#define HYCOL_GOLDEN_MODELS(X)@entries@
#endif
" @ONLY)
  add_executable(hycol-fw-golden golden_gen.c)
  target_include_directories(hycol-fw-golden PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}" "${CMAKE_CURRENT_BINARY_DIR}")
  target_compile_options(hycol-fw-golden PRIVATE -Wall -Wextra -pedantic)
  set_target_properties(hycol-fw-golden PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_link_libraries(hycol-fw-golden PRIVATE hycol_fw_model ${targets} m)

  # The whole loop on the fixed-point model (gateway_golden.c): the host's
  # run writes the CRC the Cortex-M3 run must reproduce. Linked with
  # hycol_fw_loop_q and the generated configuration's source (not
  # hycol_gateway_<name>, which brings the float loop).
  set(gateway_golden_targets "")
  foreach(name IN LISTS hycol_golden_models)
    set(config "${PROJECT_SOURCE_DIR}/generated/${name}/${name}_gateway.c")
    if(NOT EXISTS "${config}")
      continue()
    endif()
    add_executable(hycol-fw-gateway-golden-${name} gateway_golden.c "${config}")
    set(pose "${hycol_golden_pose_hookquad}")
    if(DEFINED hycol_golden_pose_${name})
      set(pose "${hycol_golden_pose_${name}}")
    endif()
    target_compile_definitions(hycol-fw-gateway-golden-${name} PRIVATE HYCOL_GOLDEN_ROBOT=${name}
      "HYCOL_GOLDEN_HEADER=\"hycol_gateway_${name}.h\"" "HYCOL_GOLDEN_POSE=${pose}")
    target_compile_options(hycol-fw-gateway-golden-${name} PRIVATE -Wall -Wextra -Wdouble-promotion -Werror)
    set_target_properties(hycol-fw-gateway-golden-${name} PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
    target_link_libraries(hycol-fw-gateway-golden-${name} PRIVATE hycol_fw_loop_q hycol_model_${name})
    list(APPEND gateway_golden_targets hycol-fw-gateway-golden-${name})
  endforeach()
  add_custom_target(hycol-fw-gateway-golden DEPENDS ${gateway_golden_targets})
  return()
endif()

# ----------------------------------------------------------------- cross
set(HYCOL_GOLDEN_DIR "" CACHE PATH "Folder with the golden_<name>.c written by hycol-fw-golden (boards/qemu-mps2/check.sh)")
set(HYCOL_FW_PATHS "f32" CACHE STRING "Paths the QEMU runners check: f32 and/or q (a list)")

set(run_f32 0)
set(run_q 0)
if("f32" IN_LIST HYCOL_FW_PATHS)
  set(run_f32 1)
endif()
if("q" IN_LIST HYCOL_FW_PATHS)
  set(run_q 1)
endif()

# Elementary functions: cost per call (newlib vs hycol/fast_math_f32.h) and errors.
hycol_qemu_executable(hycol-qemu-mathbench math_bench.c "${PROJECT_SOURCE_DIR}/firmware/src/fast_math_f32.c")
target_compile_options(hycol-qemu-mathbench PRIVATE -Wall -Wextra)
target_include_directories(hycol-qemu-mathbench PRIVATE "${PROJECT_SOURCE_DIR}/firmware/include")
set_target_properties(hycol-qemu-mathbench PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
add_test(NAME qemu.mathbench COMMAND hycol-qemu-mathbench)
set_tests_properties(qemu.mathbench PROPERTIES LABELS "qemu;bench" TIMEOUT ${HYCOL_QEMU_TIMEOUT})

# Size probes: the same startup with and without one evaluation of the
# model; the difference is what the library + model (+ the libm they pull
# in) cost in flash and static RAM.
hycol_qemu_executable(hycol-size-base size_probe.c)
target_compile_definitions(hycol-size-base PRIVATE HYCOL_PROBE_BASE=1)
target_link_libraries(hycol-size-base PRIVATE hycol_fw_model)

# profile.py runs the per-function profiles (profile-<name>, profile-gateway-<name>).
find_package(Python3 COMPONENTS Interpreter)

foreach(name IN LISTS hycol_golden_models)
  set(path_f32 ${run_f32})
  set(path_q ${run_q})
  set(golden "${HYCOL_GOLDEN_DIR}/golden_${name}.c")
  set(HYCOL_GOLDEN_COUNT_${name} 64)
  if(EXISTS "${golden}")
    file(STRINGS "${golden}" count_line REGEX "^ \\* [0-9]+ configurations")
    if(count_line MATCHES "([0-9]+) configurations")
      set(HYCOL_GOLDEN_COUNT_${name} ${CMAKE_MATCH_1})
    endif()
  endif()
  if(NOT path_f32 AND NOT path_q)
    add_test(NAME qemu.golden.${name} COMMAND ${CMAKE_COMMAND} -E echo
      "${name}: nothing to check on this core (HYCOL_FW_PATHS '${HYCOL_FW_PATHS}')")
    set_tests_properties(qemu.golden.${name} PROPERTIES LABELS qemu WILL_FAIL TRUE)
  elseif(HYCOL_GOLDEN_DIR AND EXISTS "${golden}")
    hycol_qemu_executable(hycol-golden-${name} golden_runner.c "${golden}")
    target_include_directories(hycol-golden-${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
    target_compile_definitions(hycol-golden-${name} PRIVATE HYCOL_GOLDEN_MODEL=${name}
      "HYCOL_GOLDEN_MODEL_HEADER=\"hycol_model_${name}.h\"" HYCOL_GOLDEN_F32=${path_f32} HYCOL_GOLDEN_Q=${path_q})
    target_compile_options(hycol-golden-${name} PRIVATE -Wall -Wextra -Wdouble-promotion -Werror)
    target_link_libraries(hycol-golden-${name} PRIVATE hycol_fw_model hycol_model_${name})
    add_test(NAME qemu.golden.${name} COMMAND hycol-golden-${name})
    set_tests_properties(qemu.golden.${name} PROPERTIES LABELS qemu TIMEOUT ${HYCOL_QEMU_TIMEOUT}
      FAIL_REGULAR_EXPRESSION "FAIL")

    # Per-function instruction profile (not a test): cmake --build ... --target profile-<name>
    hycol_qemu_executable(hycol-profile-${name} EXCLUDE_FROM_ALL profile_main.c "${golden}")
    target_include_directories(hycol-profile-${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
    target_compile_definitions(hycol-profile-${name} PRIVATE HYCOL_GOLDEN_MODEL=${name}
      "HYCOL_GOLDEN_MODEL_HEADER=\"hycol_model_${name}.h\"" HYCOL_GOLDEN_F32=${path_f32} HYCOL_GOLDEN_Q=${path_q})
    target_link_libraries(hycol-profile-${name} PRIVATE hycol_fw_model hycol_model_${name})
    set(phases "")
    if(path_f32)
      list(APPEND phases f32-typical f32-worst)
    endif()
    if(path_q)
      list(APPEND phases q-typical q-worst)
    endif()
    string(REPLACE ";" "," phases "${phases}")
    if(Python3_Interpreter_FOUND)
      add_custom_target(profile-${name}
        COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/profile.py" --qemu "${HYCOL_QEMU_SYSTEM_ARM}"
          --machine ${HYCOL_QEMU_MACHINE} --elf $<TARGET_FILE:hycol-profile-${name}> --phases ${phases}
          --evaluations ${HYCOL_GOLDEN_COUNT_${name}}
        DEPENDS hycol-profile-${name} USES_TERMINAL)
    endif()
  else()
    # Not silently skipped: the test fails and says how to make the vectors.
    add_test(NAME qemu.golden.${name} COMMAND ${CMAKE_COMMAND} -E echo
      "no golden vectors ${golden}: run boards/qemu-mps2/check.sh HOST_BUILD_DIR, or configure with -DHYCOL_GOLDEN_DIR=...")
    set_tests_properties(qemu.golden.${name} PROPERTIES LABELS qemu WILL_FAIL TRUE)
  endif()

  # The gateway's tick on the generated configuration (docs/performance.md):
  # the loop's instructions per tick against its budget, on the float core.
  # The asserted limit is #7's goal, 2,000 instructions for the loop's worst
  # tick (deterministic counts; measured worst, docs/performance.md: hookquad
  # (MIT) 1,880 since #10's clearance threshold, Solo-12 (moteus) 2,000 since the stiffness scaling of #8).
  set(gateway_limit 2000)
  if(path_f32 AND TARGET hycol_gateway_${name})
    hycol_qemu_executable(hycol-gateway-${name} gateway_bench.c)
    target_compile_definitions(hycol-gateway-${name} PRIVATE HYCOL_BENCH_ROBOT=${name}
      "HYCOL_BENCH_HEADER=\"hycol_gateway_${name}.h\"" HYCOL_BENCH_LOOP_LIMIT=${gateway_limit}u)
    target_compile_options(hycol-gateway-${name} PRIVATE -Wall -Wextra -Wdouble-promotion -Werror)
    target_link_libraries(hycol-gateway-${name} PRIVATE hycol_gateway_${name})
    add_test(NAME qemu.gateway.${name} COMMAND hycol-gateway-${name})
    set_tests_properties(qemu.gateway.${name} PROPERTIES LABELS "qemu;bench;loop" TIMEOUT ${HYCOL_QEMU_TIMEOUT}
      FAIL_REGULAR_EXPRESSION "FAIL")
    # Per-function profile of the armed and busy ticks (not a test): cmake --build ... --target profile-gateway-<name>
    if(Python3_Interpreter_FOUND)
      hycol_qemu_executable(hycol-gateway-profile-${name} EXCLUDE_FROM_ALL gateway_bench.c)
      target_compile_definitions(hycol-gateway-profile-${name} PRIVATE HYCOL_BENCH_ROBOT=${name}
        "HYCOL_BENCH_HEADER=\"hycol_gateway_${name}.h\"" HYCOL_BENCH_PROFILE=1 HYCOL_BENCH_TICKS=400u
        HYCOL_BENCH_BUSY_TICKS=50u)
      target_link_libraries(hycol-gateway-profile-${name} PRIVATE hycol_gateway_${name})
      add_custom_target(profile-gateway-${name}
        COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/profile.py" --qemu "${HYCOL_QEMU_SYSTEM_ARM}"
          --machine ${HYCOL_QEMU_MACHINE} --elf $<TARGET_FILE:hycol-gateway-profile-${name}> --phases armed,busy
          --skip-call hycol_evaluate_f32@hycol_gw_tick
          --evaluations 400,50
        DEPENDS hycol-gateway-profile-${name} USES_TERMINAL)
    endif()
  endif()

  # The whole loop on the fixed-point model, on a core without an FPU
  # (cortex-m3, HYCOL_GW_FIXED_POINT): the frames of gateway_golden.c's run
  # against the host's (its CRC in HYCOL_GOLDEN_DIR/golden_gateway_<name>.h).
  if(path_q AND HYCOL_GW_FIXED_POINT AND TARGET hycol_gateway_${name})
    set(expected "${HYCOL_GOLDEN_DIR}/golden_gateway_${name}.h")
    if(HYCOL_GOLDEN_DIR AND EXISTS "${expected}")
      hycol_qemu_executable(hycol-gateway-golden-${name} gateway_golden.c)
      set(pose "${hycol_golden_pose_hookquad}")
      if(DEFINED hycol_golden_pose_${name})
        set(pose "${hycol_golden_pose_${name}}")
      endif()
      target_compile_definitions(hycol-gateway-golden-${name} PRIVATE HYCOL_GOLDEN_ROBOT=${name}
        "HYCOL_GOLDEN_HEADER=\"hycol_gateway_${name}.h\"" "HYCOL_GOLDEN_EXPECTED_HEADER=\"${expected}\""
        "HYCOL_GOLDEN_POSE=${pose}")
      target_compile_options(hycol-gateway-golden-${name} PRIVATE -Wall -Wextra -Wdouble-promotion -Werror)
      target_link_libraries(hycol-gateway-golden-${name} PRIVATE hycol_gateway_${name})
      set_property(TARGET hycol-gateway-golden-${name} APPEND PROPERTY LINK_DEPENDS "${expected}")
      add_test(NAME qemu.gateway-golden.${name} COMMAND hycol-gateway-golden-${name})
      set_tests_properties(qemu.gateway-golden.${name} PROPERTIES LABELS "qemu;loop" TIMEOUT ${HYCOL_QEMU_TIMEOUT}
        FAIL_REGULAR_EXPRESSION "FAIL")
    else()
      add_test(NAME qemu.gateway-golden.${name} COMMAND ${CMAKE_COMMAND} -E echo
        "no ${expected}: run boards/qemu-mps2/check.sh HOST_BUILD_DIR")
      set_tests_properties(qemu.gateway-golden.${name} PROPERTIES LABELS qemu WILL_FAIL TRUE)
    endif()
  endif()

  if(NOT path_f32 AND NOT path_q)
    continue()
  endif()
  hycol_qemu_executable(hycol-size-${name} size_probe.c)
  target_compile_definitions(hycol-size-${name} PRIVATE HYCOL_PROBE_MODEL=${name}
    "HYCOL_PROBE_MODEL_HEADER=\"hycol_model_${name}.h\"" HYCOL_PROBE_F32=${path_f32} HYCOL_PROBE_Q=${path_q})
  target_link_libraries(hycol-size-${name} PRIVATE hycol_fw_model hycol_model_${name})
  add_test(NAME size.${name}
    COMMAND ${CMAKE_COMMAND} "-DSIZE=${CMAKE_SIZE}" "-DBASE=$<TARGET_FILE:hycol-size-base>"
      "-DPROBE=$<TARGET_FILE:hycol-size-${name}>" "-DOBJECTS=$<TARGET_FILE:hycol_fw_model>;$<TARGET_FILE:hycol_model_${name}>"
      "-DMODEL=${name}" "-DCORE=${HYCOL_QEMU_MACHINE}" -P "${CMAKE_CURRENT_SOURCE_DIR}/size_report.cmake")
  set_tests_properties(size.${name} PROPERTIES LABELS size)
endforeach()
