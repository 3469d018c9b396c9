# Host test suite, one ctest label per executable (kinematics, model,
# collision, cli, data). Tests on Solo-12 need ../shared: they skip outside CI
# when it is missing and fail in CI (CI=true).
add_library(hycol_test_support STATIC test_support.cpp)
target_include_directories(hycol_test_support PUBLIC .)
target_link_libraries(hycol_test_support PUBLIC hycol_host GTest::gtest PRIVATE hycol_warnings)
target_compile_definitions(hycol_test_support PUBLIC
  HYCOL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  HYCOL_SHARED_DIR="${HYCOL_SHARED_DIR}"
  HYCOL_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
  HYCOL_CLI_PATH="$<TARGET_FILE:hycol>")
if(HYCOL_PRECOMPILED_HEADERS)
  target_precompile_headers(hycol_test_support PRIVATE <gtest/gtest.h> <Eigen/Core> <Eigen/Geometry> <nlohmann/json.hpp>)
endif()

function(hycol_add_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE hycol_test_support hycol_warnings GTest::gtest_main fcl
    nlohmann_json::nlohmann_json PkgConfig::TINYXML)
  add_dependencies(${name} hycol)
  # One precompiled GoogleTest + Eigen + JSON for every test executable.
  if(HYCOL_PRECOMPILED_HEADERS)
    if(TARGET hycol_test_support)
      target_precompile_headers(${name} REUSE_FROM hycol_test_support)
    endif()
  endif()
  gtest_discover_tests(${name}
    TEST_PREFIX "${name}."
    PROPERTIES LABELS ${label}
    DISCOVERY_TIMEOUT 60)
endfunction()

hycol_add_test(test_kinematics kinematics test_kinematics_solo12.cpp test_jacobian.cpp)
hycol_add_test(test_model model test_meshes.cpp test_robot_config.cpp test_resource_resolver.cpp
  test_urdf_loader.cpp)
hycol_add_test(test_collision collision test_fcl_primitives.cpp test_collision_solo12.cpp)
hycol_add_test(test_cli cli test_cli_errors.cpp test_cli_fk.cpp test_cli_collide.cpp)
hycol_add_test(test_shared_data data test_shared_data.cpp)
hycol_add_test(test_capsules capsules test_capsule_distance.cpp test_capsule_jacobian.cpp test_capsule_fit.cpp
  test_capsule_cover.cpp)
hycol_add_test(test_triage triage test_bodies.cpp test_triage.cpp test_conservative.cpp)
hycol_add_test(test_firmware firmware test_fw_mlp.cpp test_fw_fast_math.cpp test_fw_fixed_math.cpp
  test_fw_fixed_model.cpp)
# hycol_fw_models: the firmware library with every generated model
# (host/tools/hycol-fw-eval/CMakeLists.txt).
target_link_libraries(test_firmware PRIVATE hycol_fw_models)
hycol_add_test(test_fw_model firmware test_fw_model.cpp test_cli_fw_eval.cpp)
target_link_libraries(test_fw_model PRIVATE hycol_fw_models)
target_compile_definitions(test_fw_model PRIVATE HYCOL_FW_EVAL_PATH="$<TARGET_FILE:hycol-fw-eval>")
add_dependencies(test_fw_model hycol-fw-eval)
hycol_add_test(test_determinism determinism test_det_math.cpp test_levenberg_marquardt.cpp)
hycol_add_test(test_reproducibility reproducibility test_reproducibility.cpp)
# The gateway's driver codecs (firmware/can): golden vectors (label loop, #7).
hycol_add_test(test_can loop test_can_codecs.cpp test_can_slcan.cpp)
target_link_libraries(test_can PRIVATE hycol_fw_can)
# The can: section and `hycol busplan`: frame bits, bus plans, refusals (label loop, #7).
hycol_add_test(test_busplan loop test_busplan.cpp)
# The gateway loop (firmware/loop) on a scripted board, with the bundled robot's model.
hycol_add_test(test_gateway loop test_gateway.cpp)
target_link_libraries(test_gateway PRIVATE hycol_fw_loop hycol_fw_models hycol_gateway_hookquad hycol_gateway_solo12)
hycol_add_test(test_joint_space joint_space test_surface_sampling.cpp test_surface_distance.cpp test_mlp.cpp
  test_conservative_offset.cpp test_fourier_model.cpp test_svm_model.cpp test_field_plots.cpp test_cli_train.cpp)

# `hycol generate` (label generate): the generator, and the committed models of
# generated/ (hookquad, Solo-12) compiled with the firmware's flags and checked
# by the firmware (hycol_fw_models, host/tools/hycol-fw-eval/CMakeLists.txt).
foreach(name hookquad solo12)
  if(NOT TARGET hycol_model_${name})
    message(FATAL_ERROR "generated/${name} is missing: run `hycol generate host/robots/${name}/robot.yaml -o generated/${name}`")
  endif()
endforeach()
# The soft-board's SocketCAN layer (boards/linux-vcan), without CAN in the kernel.
if(TARGET hycol_board_socketcan)
  hycol_add_test(test_socketcan loop test_socketcan.cpp)
  target_link_libraries(test_socketcan PRIVATE hycol_board_socketcan)
endif()
# hycol-motorsim's drives against the real gateway (boards/linux-vcan/motorsim).
if(TARGET hycol_motorsim_drivers)
  hycol_add_test(test_motorsim loop test_motorsim.cpp)
  target_link_libraries(test_motorsim PRIVATE hycol_motorsim_drivers hycol_gateway_hookquad hycol_gateway_solo12)
  hycol_add_test(test_simulated_bus loop test_simulated_bus.cpp)
  target_link_libraries(test_simulated_bus PRIVATE hycol_motorsim_drivers)
  hycol_add_test(test_linux_vcan_cli loop test_linux_vcan_cli.cpp)
  target_compile_definitions(test_linux_vcan_cli PRIVATE HYCOL_MOTORSIM_PATH="$<TARGET_FILE:hycol-motorsim>"
    HYCOL_SOFTBOARD_PATH="$<TARGET_FILE:hycol-softboard>")
  add_dependencies(test_linux_vcan_cli hycol-motorsim hycol-softboard)
endif()
# `hycol validate` (#9): the in-memory firmware model against the compiled one,
# and the validation's counts.
hycol_add_test(test_validate validate test_validate.cpp)
target_link_libraries(test_validate PRIVATE hycol_fw_models)
hycol_add_test(test_generate generate test_generate.cpp test_generated_c.cpp)
target_link_libraries(test_generate PRIVATE hycol_fw_models)

# The STM32G474 board's driver logic (boards/stm32g474): FDCAN bit timing,
# message RAM, filters and elements, the driver on a register block in
# memory, the clock tree. Plain C against the reference manual's values: no
# host library needed.
add_executable(test_stm32g474 test_stm32g474_fdcan_timing.cpp test_stm32g474_fdcan_message_ram.cpp
  test_stm32g474_fdcan.cpp test_stm32g474_clock_tree.cpp)
target_link_libraries(test_stm32g474 PRIVATE hycol_stm32g474_drivers hycol_warnings GTest::gtest_main)
gtest_discover_tests(test_stm32g474 TEST_PREFIX "test_stm32g474." PROPERTIES LABELS board DISCOVERY_TIMEOUT 60)
