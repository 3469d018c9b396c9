# The gateway loop on QEMU mps2-an386 over SLCAN lines (docs/qemu-slcan.md):
# hycol-qemu-gateway-<name>.elf for every generated robot with a gateway
# configuration whose motor buses are all classic CAN (the motor lines go
# to Linux's slcan, classic only: the bundled hookquad; Solo-12's FD buses
# are skipped). Float path only (the cortex-m4f preset): the gateway runs
# the float model.
if(DEFINED HYCOL_FW_PATHS AND NOT "f32" IN_LIST HYCOL_FW_PATHS)
  message(STATUS "hycol: no QEMU gateway (HYCOL_FW_PATHS '${HYCOL_FW_PATHS}' has no f32)")
  return()
endif()
if(NOT CMAKE_C_FLAGS MATCHES "-mfpu=fpv" OR CMAKE_C_FLAGS MATCHES "-mfloat-abi=soft")
  message(STATUS "hycol: no QEMU gateway (the core has no FPU)")
  return()
endif()

include(HycolGenerated)
hycol_generated_models(qemu_gateway_models)
foreach(name IN LISTS qemu_gateway_models)
  if(NOT TARGET hycol_gateway_${name})
    continue()
  endif()
  # The configuration's buses, in order: {.name = "...", ..., .fd = N}; a
  # motor bus (not .host_bus) with .fd = 1 cannot go to Linux's slcan.
  get_target_property(gateway_sources hycol_gateway_${name} SOURCES)
  list(GET gateway_sources 0 gateway_source)
  file(STRINGS "${gateway_source}" host_line REGEX "\\.host_bus = [0-9]+")
  file(STRINGS "${gateway_source}" bus_lines REGEX "\\{\\.name = \"[^\"]*\",.*\\.fd = [01]\\}")
  if(NOT host_line MATCHES "\\.host_bus = ([0-9]+)" OR NOT bus_lines)
    message(STATUS "hycol: no QEMU gateway for ${name} (its buses not found in ${gateway_source})")
    continue()
  endif()
  set(host_bus ${CMAKE_MATCH_1})
  set(index 0)
  set(fd_motor_bus "")
  foreach(bus_line IN LISTS bus_lines)
    if(NOT index EQUAL host_bus AND bus_line MATCHES "\\.fd = 1")
      string(REGEX REPLACE ".*\\.name = \"([^\"]*)\".*" "\\1" bus_name "${bus_line}")
      list(APPEND fd_motor_bus "${bus_name}")
    endif()
    math(EXPR index "${index} + 1")
  endforeach()
  if(fd_motor_bus)
    list(JOIN fd_motor_bus ", " fd_motor_bus)
    message(STATUS "hycol: no QEMU gateway for ${name} (CAN FD motor buses: ${fd_motor_bus})")
    continue()
  endif()

  set(elf hycol-qemu-gateway-${name})
  hycol_qemu_executable(${elf} main.c serial_board.c control_line.c uart.c)
  set_target_properties(${elf} PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_include_directories(${elf} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_compile_definitions(${elf} PRIVATE HYCOL_IMAGE_NAME="${name}"
    HYCOL_IMAGE_HEADER="hycol_gateway_${name}.h" HYCOL_IMAGE_CONFIG=hycol_${name}_gateway HYCOL_IMAGE_MODEL=hycol_${name}_f32)
  target_compile_options(${elf} PRIVATE -pedantic -Wall -Wextra -Wconversion -Wdouble-promotion -Werror)
  target_link_libraries(${elf} PRIVATE hycol_gateway_${name} hycol_fw_can)
endforeach()
