# cmake -DCOMMAND=<list> -DEXPECT_EXIT=<n> [-DEXPECT_OUTPUT=<regex>] [-DTIMEOUT=<s>] -P expect.cmake
# Runs COMMAND (a QEMU command line) and fails unless its exit status is
# EXPECT_EXIT and, when given, its output (stdout + stderr) matches
# EXPECT_OUTPUT. Used for the board's self-tests, where a failing program is
# the expected outcome.
if(NOT DEFINED TIMEOUT OR TIMEOUT STREQUAL "")
  set(TIMEOUT 120)
endif()
execute_process(COMMAND ${COMMAND}
  RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT ${TIMEOUT})
message("${out}${err}")
if(NOT "${status}" STREQUAL "${EXPECT_EXIT}")
  message(FATAL_ERROR "exit status '${status}', expected ${EXPECT_EXIT}")
endif()
if(NOT EXPECT_OUTPUT STREQUAL "" AND NOT "${out}${err}" MATCHES "${EXPECT_OUTPUT}")
  message(FATAL_ERROR "output does not match '${EXPECT_OUTPUT}'")
endif()
message("exit status ${status} as expected")
