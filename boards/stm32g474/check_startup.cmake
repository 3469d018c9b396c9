# Fails the build when the reset handler branches into CCM SRAM (0x1000 0000
# - 0x1000 7FFF) or to a long-branch veneer, before it has copied the code
# there: on silicon that is a fault at the first boot.
#   cmake -DOBJDUMP=arm-none-eabi-objdump -DELF=x.elf -P check_startup.cmake
execute_process(COMMAND "${OBJDUMP}" -d --disassemble=Reset_Handler "${ELF}" OUTPUT_VARIABLE code RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR NOT code MATCHES "<Reset_Handler>:")
  message(FATAL_ERROR "check_startup: cannot disassemble Reset_Handler in ${ELF}")
endif()
string(REGEX MATCHALL "\tb[a-z.]*[ \t]+[0-9a-f]+ <[^>]+>" branches "${code}")
foreach(branch IN LISTS branches)
  if(branch MATCHES "veneer" OR branch MATCHES "[ \t]1000[0-7][0-9a-f][0-9a-f][0-9a-f] <")
    message(FATAL_ERROR "check_startup: ${ELF}: Reset_Handler branches into CCM SRAM before filling it:${branch}")
  endif()
endforeach()
