# Board layer for the STM32G474 (Cortex-M4F at 170 MHz, three FDCAN), see
# README.md and docs/stm32g474.md.
#
# hycol_stm32g474_drivers: the board's logic that is real logic (FDCAN bit
# timing, the message RAM's layout, filter and element encoding, the FDCAN
# driver over a register block given by pointer, the clock tree's dividers).
# Portable C11: the host build compiles it for tests/host/test_stm32g474*,
# the stm32g474 preset for the image.
add_library(hycol_stm32g474_drivers STATIC
  src/fdcan_timing.c src/fdcan_message_ram.c src/fdcan.c src/clock_tree.c)
target_include_directories(hycol_stm32g474_drivers PUBLIC include)
target_link_libraries(hycol_stm32g474_drivers PUBLIC hycol_fw_can)
set_target_properties(hycol_stm32g474_drivers PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(hycol_stm32g474_drivers PRIVATE -pedantic -Wall -Wextra -Wconversion -Wdouble-promotion -Werror)
if(NOT CMAKE_CROSSCOMPILING)
  target_link_libraries(hycol_stm32g474_drivers PUBLIC hycol_sanitizers)
  return()
endif()

# ---------------------------------------------------------------- image
# (stm32g474 preset) One image per generated robot with a gateway
# configuration: hycol-stm32g474-<name>.elf/.bin/.hex/.map and its size
# report. Added in the next step.
set(HYCOL_STM32G474_HSE_HZ 24000000 CACHE STRING
    "The board's crystal in Hz (NUCLEO-G474RE: 24 MHz); 0 for none: the image runs on the HSI16 fallback, FD buses off")
set(HYCOL_STM32G474_FLASH_BYTES 524288)
set(HYCOL_STM32G474_RAM_BYTES 131072) # SRAM1 + SRAM2 + CCM SRAM

# The hardware files: start-up, clock tree, GPIO, timers, watchdog, the
# hycol_board on the three FDCAN, the image's main.
add_library(hycol_stm32g474_hardware OBJECT
  src/startup.c src/clock.c src/gpio.c src/timers.c src/watchdog.c src/board_config.c src/can_board.c)
target_include_directories(hycol_stm32g474_hardware PUBLIC include)
target_link_libraries(hycol_stm32g474_hardware PUBLIC hycol_stm32g474_drivers hycol_fw_loop)
target_compile_definitions(hycol_stm32g474_hardware PRIVATE HYCOL_STM32G474_HSE_HZ=${HYCOL_STM32G474_HSE_HZ}u)
set_target_properties(hycol_stm32g474_hardware PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(hycol_stm32g474_hardware PRIVATE -pedantic -Wall -Wextra -Wconversion -Wdouble-promotion -Werror)
# The reset handler's copy loops must stay loops: memcpy and memset are in
# CCM SRAM, which they fill (check_startup.cmake checks the result).
set_source_files_properties(src/startup.c PROPERTIES COMPILE_OPTIONS -fno-tree-loop-distribute-patterns)

include(HycolGenerated)
hycol_generated_models(stm32g474_models)
set(stm32g474_images "")
foreach(name IN LISTS stm32g474_models)
  if(NOT TARGET hycol_gateway_${name})
    continue()
  endif()
  set(image hycol-stm32g474-${name})
  add_executable(${image} src/main.c)
  set_target_properties(${image} PROPERTIES SUFFIX .elf C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
    LINK_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/stm32g474.ld")
  target_compile_definitions(${image} PRIVATE
    HYCOL_IMAGE_HEADER="hycol_gateway_${name}.h" HYCOL_IMAGE_CONFIG=hycol_${name}_gateway HYCOL_IMAGE_MODEL=hycol_${name}_f32)
  target_compile_options(${image} PRIVATE -pedantic -Wall -Wextra -Wconversion -Wdouble-promotion -Werror)
  target_link_libraries(${image} PRIVATE hycol_stm32g474_hardware hycol_gateway_${name})
  # No startup files, no heap (nothing provides _sbrk: a malloc fails the
  # link), newlib-nano only for memcpy and memset.
  target_link_options(${image} PRIVATE -nostartfiles --specs=nano.specs --specs=nosys.specs
    "-T${CMAKE_CURRENT_SOURCE_DIR}/stm32g474.ld" -Wl,--gc-sections "-Wl,-Map=$<TARGET_FILE_DIR:${image}>/${image}.map")
  add_custom_command(TARGET ${image} POST_BUILD
    COMMAND ${CMAKE_OBJCOPY} -O binary $<TARGET_FILE:${image}> $<TARGET_FILE_DIR:${image}>/${image}.bin
    COMMAND ${CMAKE_OBJCOPY} -O ihex $<TARGET_FILE:${image}> $<TARGET_FILE_DIR:${image}>/${image}.hex
    COMMAND ${CMAKE_COMMAND} "-DOBJDUMP=${CMAKE_OBJDUMP}" "-DELF=$<TARGET_FILE:${image}>"
      -P "${CMAKE_CURRENT_SOURCE_DIR}/check_startup.cmake"
    COMMAND ${CMAKE_COMMAND} "-DSIZE=${CMAKE_SIZE}" "-DELF=$<TARGET_FILE:${image}>" "-DNAME=${name}"
      "-DFLASH_LIMIT=${HYCOL_STM32G474_FLASH_BYTES}" "-DRAM_LIMIT=${HYCOL_STM32G474_RAM_BYTES}"
      "-DOUT=$<TARGET_FILE_DIR:${image}>/${image}.size.txt" -P "${CMAKE_CURRENT_SOURCE_DIR}/size_report.cmake"
    VERBATIM)
  list(APPEND stm32g474_images ${image})
endforeach()
if(NOT stm32g474_images)
  message(FATAL_ERROR "boards/stm32g474: no generated robot has a gateway configuration (a can: section)")
endif()
