# The gateway loop (C11, freestanding, no heap): the state machine, the host
# link, scheduling and telemetry between the controller, the driver codecs
# (firmware/can) and the model library. Boards implement hycol_board.
#
# The loop of a board without an FPU evaluates the fixed-point model
# (HYCOL_GW_FIXED_POINT, hycol/loop/gateway.h): the cortex-m3 preset builds
# hycol_fw_loop that way (-DHYCOL_GW_FIXED_POINT=ON); the host builds both,
# hycol_fw_loop_q for the tests of that variant.
option(HYCOL_GW_FIXED_POINT "Build hycol_fw_loop on the fixed-point model (boards without an FPU)" OFF)

function(hycol_fw_loop_library name fixed)
  add_library(${name} STATIC src/gateway.c src/gateway_config.c src/host_link.c)
  target_include_directories(${name} PUBLIC include)
  target_link_libraries(${name} PUBLIC hycol_fw_can hycol_fw_model)
  target_compile_definitions(${name} PUBLIC HYCOL_GW_FIXED_POINT=${fixed})
  set_target_properties(${name} PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_compile_options(${name} PRIVATE -pedantic -Wall -Wextra -Wconversion -Wdouble-promotion -Werror)
  if(NOT CMAKE_CROSSCOMPILING)
    target_link_libraries(${name} PUBLIC hycol_sanitizers)
  endif()
endfunction()

if(HYCOL_GW_FIXED_POINT)
  hycol_fw_loop_library(hycol_fw_loop 1)
else()
  hycol_fw_loop_library(hycol_fw_loop 0)
endif()
if(NOT CMAKE_CROSSCOMPILING)
  hycol_fw_loop_library(hycol_fw_loop_q 1)
endif()
