# hycol_generated_model(NAME DIR): a static library hycol_model_<NAME> of the
# C sources that `hycol generate ROBOT -o DIR` wrote (hycol_model_<NAME>.h,
# <NAME>_info.c, <NAME>_f32.c, <NAME>_q.c; docs/generate.md), compiled with
# the firmware's strict C11 flags and linked with the firmware model library
# hycol_fw_model (which must exist in the same build, host or Cortex-M).
# Link it by name and include "hycol_model_<NAME>.h":
#
#   include(HycolGenerated)
#   hycol_generated_model(hookquad ${PROJECT_SOURCE_DIR}/generated/hookquad)
#   target_link_libraries(my_target PRIVATE hycol_model_hookquad)
include_guard(GLOBAL)

function(hycol_generated_model name dir)
  if(NOT IS_ABSOLUTE "${dir}")
    set(dir "${CMAKE_CURRENT_SOURCE_DIR}/${dir}")
  endif()
  if(NOT name MATCHES "^[A-Za-z_][A-Za-z0-9_]*$")
    message(FATAL_ERROR "hycol_generated_model: '${name}' is not a C identifier")
  endif()
  set(sources "${dir}/${name}_info.c" "${dir}/${name}_f32.c" "${dir}/${name}_q.c")
  foreach(file "${dir}/hycol_model_${name}.h" ${sources})
    if(NOT EXISTS "${file}")
      message(FATAL_ERROR "hycol_generated_model(${name}): ${file} not found; run `hycol generate ROBOT -o ${dir}`")
    endif()
  endforeach()
  add_library(hycol_model_${name} STATIC ${sources})
  target_include_directories(hycol_model_${name} PUBLIC "${dir}")
  target_link_libraries(hycol_model_${name} PUBLIC hycol_fw_model)
  set_target_properties(hycol_model_${name} PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  # The firmware's flags (firmware/CMakeLists.txt).
  target_compile_options(hycol_model_${name} PRIVATE -pedantic -Wall -Wextra -Wconversion -Wdouble-promotion -Werror)
endfunction()
