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
  if(HYCOL_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
  endif()
else()
  # Cross build for Cortex-M (presets cortex-m4f / cortex-m3, toolchain
  # cmake/arm-none-eabi.cmake): the firmware library, the QEMU board and the
  # golden-vector runners of the generated models, run by ctest under QEMU.
  enable_testing()
  add_subdirectory(firmware)
  add_subdirectory(boards/qemu-mps2)
endif()
# Golden vectors (docs/cortex-m.md): the generated models' libraries, the
# host generator hycol-fw-golden (host build) or the QEMU runners (cross build).
add_subdirectory(tests/qemu)
