# cmake -DSIZE=arm-none-eabi-size -DBASE=base.elf -DPROBE=probe.elf -DOBJECTS=a.a;b.a
#       -DMODEL=name -DCORE=machine -P size_report.cmake
# Prints what the firmware library + one generated model add to a program:
# PROBE (board + check + one evaluation + a static hycol_data_*) minus BASE
# (the board alone), in flash (text + data) and static RAM (data + bss), and
# the archive members' own sizes. Issue #5 goals: <= 32 KiB flash, <= 8 KiB
# RAM (static + the stack of one evaluation, which the QEMU runner measures).
function(berkeley file out_text out_data out_bss)
  execute_process(COMMAND "${SIZE}" -B "${file}" OUTPUT_VARIABLE out RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${SIZE} ${file} failed")
  endif()
  string(REGEX MATCH "\n *([0-9]+)[ \t]+([0-9]+)[ \t]+([0-9]+)" m "${out}")
  if(NOT m)
    message(FATAL_ERROR "cannot read the output of ${SIZE}: ${out}")
  endif()
  set(${out_text} ${CMAKE_MATCH_1} PARENT_SCOPE)
  set(${out_data} ${CMAKE_MATCH_2} PARENT_SCOPE)
  set(${out_bss} ${CMAKE_MATCH_3} PARENT_SCOPE)
endfunction()

berkeley("${BASE}" bt bd bb)
berkeley("${PROBE}" pt pd pb)
math(EXPR text "${pt} - ${bt}")
math(EXPR data "${pd} - ${bd}")
math(EXPR bss "${pb} - ${bb}")
math(EXPR flash "${text} + ${data}")
math(EXPR ram "${data} + ${bss}")

execute_process(COMMAND "${SIZE}" -t ${OBJECTS} OUTPUT_VARIABLE members)
message("archive members (text data bss):\n${members}")
execute_process(COMMAND "${SIZE}" -B "${BASE}" "${PROBE}" OUTPUT_VARIABLE both)
message("${both}")
if(flash LESS_EQUAL 32768)
  set(flash_goal "met")
else()
  set(flash_goal "NOT met")
endif()
message("SIZE ${MODEL} ${CORE}: library + model + the libc/libm they pull in: text ${text} B, data ${data} B, "
        "bss ${bss} B (includes the static hycol_data_*) -> flash ${flash} B (goal <= 32768: ${flash_goal}), "
        "static RAM ${ram} B (+ the stack of one evaluation, see qemu.golden.${MODEL}; goal <= 8192 together)")
