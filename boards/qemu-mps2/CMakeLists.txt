# Board layer for QEMU mps2-an386 (Cortex-M4F) / mps2-an385 (Cortex-M3), cross
# builds only (presets cortex-m4f / cortex-m3). See README.md.
#
# hycol_qemu_executable(TARGET sources...)  an ELF with this board's startup,
#     linker script and semihosting (newlib rdimon), run under QEMU by
#     add_test(NAME ... COMMAND TARGET) (its CROSSCOMPILING_EMULATOR).
# hycol_qemu_add_test(NAME TARGET EXIT CODE [OUTPUT REGEX])  runs TARGET and
#     checks QEMU's exit status and (optionally) the output.

set(HYCOL_QEMU_MACHINE "" CACHE STRING "qemu-system-arm machine: mps2-an386 (Cortex-M4F) or mps2-an385 (Cortex-M3)")
if(NOT HYCOL_QEMU_MACHINE)
  if(CMAKE_C_FLAGS MATCHES "cortex-m4")
    set(HYCOL_QEMU_MACHINE mps2-an386)
  else()
    set(HYCOL_QEMU_MACHINE mps2-an385)
  endif()
endif()
set(HYCOL_QEMU_TIMEOUT 120 CACHE STRING "Seconds a QEMU test may run")
find_program(HYCOL_QEMU_SYSTEM_ARM qemu-system-arm)
if(NOT HYCOL_QEMU_SYSTEM_ARM)
  message(WARNING "qemu-system-arm not found: the QEMU tests will fail (apt-get install qemu-system-arm)")
  set(HYCOL_QEMU_SYSTEM_ARM qemu-system-arm)
endif()
# -icount shift=0: one instruction = 1 ns of virtual time (SysTick: 40 per count).
set(HYCOL_QEMU_COMMAND "${HYCOL_QEMU_SYSTEM_ARM};-M;${HYCOL_QEMU_MACHINE};-nographic;-semihosting;-icount;shift=0;-kernel"
    CACHE INTERNAL "QEMU command line, the ELF appended")
message(STATUS "hycol: QEMU tests on ${HYCOL_QEMU_MACHINE}: ${HYCOL_QEMU_COMMAND}")

add_library(hycol_board_qemu_mps2 OBJECT src/startup.c src/semihost.c src/icount.c src/stack.c)
target_include_directories(hycol_board_qemu_mps2 PUBLIC include)
set_target_properties(hycol_board_qemu_mps2 PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(hycol_board_qemu_mps2 PRIVATE -Wall -Wextra -Wconversion -Werror)
target_link_options(hycol_board_qemu_mps2 INTERFACE
  -nostartfiles --specs=rdimon.specs "-T${CMAKE_CURRENT_SOURCE_DIR}/mps2.ld" -Wl,--gc-sections)
target_link_libraries(hycol_board_qemu_mps2 INTERFACE m)

function(hycol_qemu_executable target)
  add_executable(${target} ${ARGN})
  set_target_properties(${target} PROPERTIES SUFFIX .elf
    CROSSCOMPILING_EMULATOR "${HYCOL_QEMU_COMMAND}"
    LINK_DEPENDS "${PROJECT_SOURCE_DIR}/boards/qemu-mps2/mps2.ld")
  target_link_libraries(${target} PRIVATE hycol_board_qemu_mps2)
  target_link_options(${target} PRIVATE "-Wl,-Map=$<TARGET_FILE:${target}>.map")
endfunction()

function(hycol_qemu_add_test name target)
  cmake_parse_arguments(arg "" "EXIT;OUTPUT" "" ${ARGN})
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${HYCOL_QEMU_COMMAND};$<TARGET_FILE:${target}>"
      "-DEXPECT_EXIT=${arg_EXIT}" "-DEXPECT_OUTPUT=${arg_OUTPUT}" "-DTIMEOUT=${HYCOL_QEMU_TIMEOUT}"
      -P "${PROJECT_SOURCE_DIR}/boards/qemu-mps2/expect.cmake")
  set_tests_properties(${name} PROPERTIES LABELS qemu TIMEOUT ${HYCOL_QEMU_TIMEOUT})
endfunction()

# Self-tests of the board: exit status through semihosting (success, failure,
# a fault), and the instruction counter against a loop of known length.
foreach(mode pass fail fault)
  hycol_qemu_executable(hycol-qemu-selftest-${mode} selftest.c)
  string(TOUPPER ${mode} MODE)
  target_compile_definitions(hycol-qemu-selftest-${mode} PRIVATE SELFTEST_${MODE}=1)
  target_compile_options(hycol-qemu-selftest-${mode} PRIVATE -Wall -Wextra -Werror)
endforeach()
hycol_qemu_add_test(qemu.selftest.pass hycol-qemu-selftest-pass EXIT 0
  OUTPUT "icount: loop of 200000 instructions measured as 2000[0-9][0-9] .*PASS")
hycol_qemu_add_test(qemu.selftest.fail hycol-qemu-selftest-fail EXIT 1 OUTPUT "deliberate failure")
hycol_qemu_add_test(qemu.selftest.fault hycol-qemu-selftest-fault EXIT 1 OUTPUT "FAULT: UsageFault")
add_subdirectory(gateway)
