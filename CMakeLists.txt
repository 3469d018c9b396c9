cmake_minimum_required(VERSION 3.25)
project(hycol VERSION 0.1.0 LANGUAGES C CXX)

# The host toolchain (C++17) and the firmware (C11) live in one tree; firmware
# presets are added by the firmware issues. Host tools need the Debian packages
# listed in cmake/HycolHostDeps.cmake.
option(HYCOL_BUILD_HOST "Build the host toolchain (hycol CLI and library)" ON)
option(HYCOL_BUILD_TESTS "Build the GoogleTest suite" ON)
option(HYCOL_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(HYCOL_PRECOMPILED_HEADERS "Precompile the heavy third-party headers (CLI11, Eigen, JSON, GoogleTest) of the host build" ON)
set(HYCOL_SHARED_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared" CACHE PATH
    "Folder with shared test data (robots/example-robot-data)")

set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(HycolCompilerOptions)

if(HYCOL_BUILD_HOST)
  include(HycolHostDeps)
  add_subdirectory(firmware)
  add_subdirectory(host)
  if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
    add_subdirectory(boards/linux-vcan)
  endif()
  # The STM32G474's driver logic, host-tested (tests/host/test_stm32g474).
  add_subdirectory(boards/stm32g474)
  if(HYCOL_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
  endif()
else()
  # Cross build for Cortex-M (toolchain cmake/arm-none-eabi.cmake), one
  # board per build: the QEMU board (presets cortex-m4f / cortex-m3: the
  # firmware library, the golden-vector runners of the generated models, run
  # by ctest under QEMU) or the STM32G474 (preset stm32g474: the images).
  set(HYCOL_BOARD qemu-mps2 CACHE STRING "The cross build's board: qemu-mps2 or stm32g474")
  set_property(CACHE HYCOL_BOARD PROPERTY STRINGS qemu-mps2 stm32g474)
  enable_testing()
  add_subdirectory(firmware)
  if(HYCOL_BOARD STREQUAL "stm32g474")
    add_subdirectory(boards/stm32g474)
    return()
  elseif(NOT HYCOL_BOARD STREQUAL "qemu-mps2")
    message(FATAL_ERROR "HYCOL_BOARD: ${HYCOL_BOARD} is neither qemu-mps2 nor stm32g474")
  endif()
  add_subdirectory(boards/qemu-mps2)
endif()
# Golden vectors (docs/cortex-m.md): the generated models' libraries, the
# host generator hycol-fw-golden (host build) or the QEMU runners (cross build).
add_subdirectory(tests/qemu)
