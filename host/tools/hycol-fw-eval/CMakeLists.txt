# hycol-fw-eval: the firmware model library (firmware/, C) with the generated
# tables (generated/<name>/), run on the host over CSV. Every folder of
# generated/ with a hycol_model_<name>.h is linked in and picked by --model.
hycol_generated_models(hycol_fw_model_names)
set(HYCOL_FW_MODEL_INCLUDES "")
set(HYCOL_FW_MODEL_ENTRIES "")
set(HYCOL_FW_MODEL_TARGETS "")
foreach(name IN LISTS hycol_fw_model_names)
  string(APPEND HYCOL_FW_MODEL_INCLUDES "#include \"hycol_model_${name}.h\"\n")
  string(APPEND HYCOL_FW_MODEL_ENTRIES
    "    {\"${name}\", &hycol_${name}_info, &hycol_${name}_f32, &hycol_${name}_q},\n")
  list(APPEND HYCOL_FW_MODEL_TARGETS hycol_model_${name})
endforeach()
configure_file(fw_models.cpp.in "${CMAKE_CURRENT_BINARY_DIR}/fw_models.cpp" @ONLY)

add_library(hycol_fw_models STATIC "${CMAKE_CURRENT_BINARY_DIR}/fw_models.cpp")
target_include_directories(hycol_fw_models PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(hycol_fw_models PUBLIC hycol_fw_model ${HYCOL_FW_MODEL_TARGETS})

add_executable(hycol-fw-eval main.cpp)
target_link_libraries(hycol-fw-eval PRIVATE hycol_fw_models hycol_warnings CLI11::CLI11)
