# Host toolchain: the robot-model library and the hycol CLI.

# The bits of a CAN frame on the wire: `hycol busplan` (through hycol_host)
# and hycol-motorsim's simulated buses (boards/linux-vcan) count them alike.
add_library(hycol_can_bits STATIC src/can_bits.cpp)
target_include_directories(hycol_can_bits PUBLIC include)
target_link_libraries(hycol_can_bits PUBLIC hycol_fw_can hycol_sanitizers PRIVATE hycol_warnings)
target_compile_features(hycol_can_bits PUBLIC cxx_std_17)

add_library(hycol_host
  src/det_math.cpp
  src/geometry.cpp
  src/model.cpp
  src/kinematics.cpp
  src/resource_resolver.cpp
  src/mesh_loader.cpp
  src/urdf_loader.cpp
  src/robot_config.cpp
  src/can_config.cpp
  src/collision_scene.cpp
  src/bodies.cpp
  src/capsule_distance.cpp
  src/capsule_jacobian.cpp
  src/capsule_fit.cpp
  src/capsule_cover.cpp
  src/srdf.cpp
  src/atomic_file.cpp
  src/triage.cpp
  src/surface_sampling.cpp
  src/parallel.cpp
  src/joint_space.cpp
  src/surface_distance.cpp
  src/distance_dataset.cpp
  src/npy.cpp
  src/mlp.cpp
  src/levenberg_marquardt.cpp
  src/mlp_training.cpp
  src/conservative_offset.cpp
  src/fourier_model.cpp
  src/svm_model.cpp
  src/field_plots.cpp
  src/safety_model.cpp
  src/c_tables.cpp
  src/firmware_model.cpp
  src/validation.cpp
  src/c_table_writer.cpp
  src/mlp_c_writer.cpp
  src/kinematics_c_writer.cpp
  src/c_text.cpp
  src/gateway_c_writer.cpp
  src/gateway_tables.cpp
  src/safety_reference.cpp)
target_include_directories(hycol_host PUBLIC include)
# zlib's crc32 for the generated tables' CRC-32 (zlib1g-dev, a dependency of libpng-dev).
find_package(ZLIB REQUIRED)
target_link_libraries(hycol_host
  # The firmware loop library (firmware/loop, with the CAN codecs and the
  # model library): the capacities and formats of `hycol generate`, the MIT
  # ranges and moteus command layout of `hycol busplan`, and the gateway
  # configuration's own check and CRC-32.
  PUBLIC Eigen3::Eigen fcl Threads::Threads nlohmann_json::nlohmann_json hycol_sanitizers hycol_fw_loop hycol_can_bits
  PRIVATE hycol_warnings NLopt::nlopt Qhull::qhull_r assimp::assimp yaml-cpp PkgConfig::URDFDOM PkgConfig::TINYXML
    nanoflann::nanoflann PkgConfig::FFTW3 hycol_libsvm PNG::PNG ZLIB::ZLIB)
target_compile_definitions(hycol_host PUBLIC HYCOL_VERSION="${PROJECT_VERSION}")
# Same bits on every machine (hycol/det_math.hpp): no fused multiply-add
# contraction, whatever the compiler's default for the target.
target_compile_options(hycol_host PRIVATE -ffp-contract=off -fno-fast-math)
if(HYCOL_PRECOMPILED_HEADERS)
  target_precompile_headers(hycol_host PRIVATE <Eigen/Core> <Eigen/Geometry> <nlohmann/json.hpp>)
endif()

add_executable(hycol
  tools/hycol/main.cpp
  tools/hycol/cli_common.cpp
  tools/hycol/cmd_inspect.cpp
  tools/hycol/cmd_fk.cpp
  tools/hycol/cmd_collide.cpp
  tools/hycol/cmd_capsules.cpp
  tools/hycol/cmd_pairs.cpp
  tools/hycol/cmd_sample.cpp
  tools/hycol/cmd_train.cpp
  tools/hycol/cmd_mirror.cpp
  tools/hycol/cmd_generate.cpp
  tools/hycol/cmd_validate.cpp
  tools/hycol/cmd_busplan.cpp)
target_link_libraries(hycol PRIVATE hycol_host hycol_warnings CLI11::CLI11 nlohmann_json::nlohmann_json)
# Under the sanitizers the commands' own sources (argument parsing and
# printing around the library) are built at -O0: 2.5x faster to compile, the
# library they call keeps -O1.
if(HYCOL_SANITIZE)
  target_compile_options(hycol PRIVATE -O0)
endif()
# CLI11, JSON and Eigen are parsed once for every command file, not ten
# times (the sanitizer build spent about a minute per command file on them).
if(HYCOL_PRECOMPILED_HEADERS)
  target_precompile_headers(hycol PRIVATE <CLI/CLI.hpp> <nlohmann/json.hpp> <Eigen/Core>)
endif()

include(HycolGenerated)
add_subdirectory(tools/hycol-fw-eval)

if(HYCOL_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
