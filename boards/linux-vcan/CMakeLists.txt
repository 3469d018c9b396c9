# The soft-board: the gateway loop on Linux SocketCAN (docs/softboard.md).
# Host builds on Linux only. Every generated robot with a gateway
# configuration (generated/<name>/<name>_gateway.c) is linked in and picked
# by --model.
hycol_generated_models(softboard_model_names)
set(SOFTBOARD_INCLUDES "")
set(SOFTBOARD_ENTRIES "")
set(softboard_targets "")
foreach(name IN LISTS softboard_model_names)
  if(TARGET hycol_gateway_${name})
    string(APPEND SOFTBOARD_INCLUDES "#include \"hycol_gateway_${name}.h\"\n#include \"hycol_model_${name}.h\"\n")
    string(APPEND SOFTBOARD_ENTRIES "    {\"${name}\", &hycol_${name}_gateway, &hycol_${name}_f32},\n")
    list(APPEND softboard_targets hycol_gateway_${name})
  endif()
endforeach()
if(NOT softboard_targets)
  message(FATAL_ERROR "boards/linux-vcan: no generated robot has a gateway configuration (a can: section)")
endif()
configure_file(softboard_models.h.in "${CMAKE_CURRENT_BINARY_DIR}/softboard_models.h" @ONLY)
configure_file(softboard_models.c.in "${CMAKE_CURRENT_BINARY_DIR}/softboard_models.c" @ONLY)

add_library(hycol_board_socketcan STATIC src/socketcan.c)
target_include_directories(hycol_board_socketcan PUBLIC include)
target_link_libraries(hycol_board_socketcan PUBLIC hycol_fw_loop)
set_target_properties(hycol_board_socketcan PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(hycol_board_socketcan PRIVATE -Wall -Wextra -Wconversion -Werror)

# The registry of the generated robots with a gateway configuration.
add_library(hycol_softboard_models STATIC "${CMAKE_CURRENT_BINARY_DIR}/softboard_models.c")
target_include_directories(hycol_softboard_models PUBLIC "${CMAKE_CURRENT_BINARY_DIR}")
target_link_libraries(hycol_softboard_models PUBLIC ${softboard_targets})

add_executable(hycol-softboard src/softboard.c)
target_link_libraries(hycol-softboard PRIVATE hycol_board_socketcan hycol_softboard_models)
set_target_properties(hycol-softboard PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(hycol-softboard PRIVATE -Wall -Wextra -Wconversion -Werror)

# hycol-motorsim's drivers (#8): MIT and moteus drives around the codecs,
# and the buses between them and the gateway, in simulated time with each
# frame's bit time; physics-free (motorsim/driver.hpp, motorsim/wire.hpp);
# host-tested in test_motorsim.
add_library(hycol_motorsim_drivers STATIC motorsim/driver.cpp motorsim/wire.cpp)
target_include_directories(hycol_motorsim_drivers PUBLIC motorsim)
target_link_libraries(hycol_motorsim_drivers PUBLIC hycol_fw_loop hycol_can_bits PRIVATE hycol_warnings)
target_compile_features(hycol_motorsim_drivers PUBLIC cxx_std_17)

# hycol-motorsim: the drives on SocketCAN and the robot's dynamics on MuJoCo
# (libmujoco-dev), the simulated clock of the soft-board.
find_package(mujoco REQUIRED)
add_executable(hycol-motorsim motorsim/main.cpp)
target_link_libraries(hycol-motorsim PRIVATE hycol_motorsim_drivers hycol_board_socketcan hycol_softboard_models
  mujoco::mujoco nlohmann_json::nlohmann_json hycol_warnings)

# hycol-pilot: the high-level controller on the host link, following a
# scenario's waypoints on the simulated clock.
add_executable(hycol-pilot pilot/main.cpp)
target_link_libraries(hycol-pilot PRIVATE hycol_board_socketcan hycol_softboard_models yaml-cpp hycol_warnings)
target_compile_features(hycol-pilot PRIVATE cxx_std_17)


# The QEMU board's world (#10, docs/qemu-slcan.md). hycol-qemu-link: in the
# soft-board's place, the motor buses forwarded to the ARM binary's SLCAN
# lines (slcan0, slcan1), the host bus and the simulator's clock on its
# control line. hycol-serial-exec: QEMU's UART sockets on fds 3, 4, ... of
# user-mode Linux (uml-run.sh --serial).
add_executable(hycol-qemu-link qemu_link/main.cpp)
target_link_libraries(hycol-qemu-link PRIVATE hycol_board_socketcan hycol_softboard_models hycol_fw_can hycol_warnings)
target_compile_features(hycol-qemu-link PRIVATE cxx_std_17)

add_executable(hycol-serial-exec qemu_link/serial_exec.c)
set_target_properties(hycol-serial-exec PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(hycol-serial-exec PRIVATE -Wall -Wextra -Wconversion -Werror)
