# Portable firmware model library (C11, freestanding). Built for the host here
# (its tests compare it with the host reference); the Cortex-M presets of #5
# build the same sources with arm-none-eabi-gcc.
add_library(hycol_fw_model STATIC src/mlp_f32.c src/crc32.c src/model_f32.c)
target_include_directories(hycol_fw_model PUBLIC include)
set_target_properties(hycol_fw_model PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(hycol_fw_model PRIVATE -pedantic -Wall -Wextra -Wconversion -Wdouble-promotion -Werror)
target_link_libraries(hycol_fw_model PUBLIC m hycol_sanitizers)
