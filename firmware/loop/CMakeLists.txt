# The gateway loop (C11, freestanding, no heap): the state machine, the host
# link, scheduling and telemetry between the controller, the driver codecs
# (firmware/can) and the model library. Boards implement hycol_board.
add_library(hycol_fw_loop STATIC src/gateway.c src/gateway_config.c src/host_link.c)
target_include_directories(hycol_fw_loop PUBLIC include)
target_link_libraries(hycol_fw_loop PUBLIC hycol_fw_can hycol_fw_model)
set_target_properties(hycol_fw_loop PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(hycol_fw_loop PRIVATE -pedantic -Wall -Wextra -Wconversion -Wdouble-promotion -Werror)
if(NOT CMAKE_CROSSCOMPILING)
  target_link_libraries(hycol_fw_loop PUBLIC hycol_sanitizers)
endif()
