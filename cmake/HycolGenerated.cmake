# hycol_generated_model(NAME DIR): a static library hycol_model_<NAME> of the
# C sources that `hycol generate ROBOT -o DIR` wrote (hycol_model_<NAME>.h,
# <NAME>_info.c, <NAME>_f32.c, <NAME>_q.c; docs/generate.md), compiled with
# the firmware's strict C11 flags and linked with the firmware model library
# hycol_fw_model (which must exist in the same build, host or Cortex-M).
# and, when DIR has <NAME>_gateway.c, hycol_gateway_<NAME> (the gateway's
# configuration, with the loop library hycol_fw_loop). Link it by name and
# include "hycol_model_<NAME>.h" (or "hycol_gateway_<NAME>.h"):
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
  # The float tables' network layers contract and round as the library's
  # generic loops do (firmware/CMakeLists.txt), so that they give equal bits.
  target_compile_options(hycol_model_${name} PRIVATE -ffp-contract=fast -fno-math-errno)
  # The gateway's configuration, when the robot config has a can: section:
  # hycol_gateway_<NAME> (hycol_gateway_<NAME>.h, <NAME>_gateway.c), with the
  # firmware loop library hycol_fw_loop.
  if(EXISTS "${dir}/${name}_gateway.c")
    add_library(hycol_gateway_${name} STATIC "${dir}/${name}_gateway.c")
    target_link_libraries(hycol_gateway_${name} PUBLIC hycol_model_${name} hycol_fw_loop)
    set_target_properties(hycol_gateway_${name} PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
    target_compile_options(hycol_gateway_${name} PRIVATE -pedantic -Wall -Wextra -Wconversion -Wdouble-promotion -Werror)
  endif()
endfunction()

# hycol_generated_models(OUT): the names of every model in generated/ (each
# folder with a hycol_model_<name>.h), each with its library
# hycol_model_<name> (made once per build, whichever part asks first). No
# model at all is a configure error.
function(hycol_generated_models out)
  file(GLOB headers CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/generated/*/hycol_model_*.h")
  set(names "")
  foreach(header IN LISTS headers)
    get_filename_component(dir "${header}" DIRECTORY)
    get_filename_component(file "${header}" NAME_WE)
    string(REGEX REPLACE "^hycol_model_" "" name "${file}")
    if(NOT TARGET hycol_model_${name})
      hycol_generated_model(${name} "${dir}")
    endif()
    list(APPEND names ${name})
  endforeach()
  if(NOT names)
    message(FATAL_ERROR "generated/ holds no model (hycol_model_<name>.h): run hycol generate (docs/generate.md)")
  endif()
  set(${out} ${names} PARENT_SCOPE)
endfunction()
