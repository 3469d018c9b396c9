# Portable firmware model library (C11, freestanding). Built for the host here
# (its tests compare it with the host reference); the Cortex-M presets of #5
# build the same sources with arm-none-eabi-gcc.
add_library(hycol_fw_model STATIC src/fast_math_f32.c src/mlp_f32.c src/crc32.c src/model_f32.c src/fixed_math.c src/model_q.c)
target_include_directories(hycol_fw_model PUBLIC include)
set_target_properties(hycol_fw_model PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(hycol_fw_model PRIVATE -pedantic -Wall -Wextra -Wconversion -Wdouble-promotion -Werror)
# Float path: fused multiply-adds where the FPU has them (Cortex-M4F VFMA;
# ISO C mode would otherwise forbid contraction) and sqrtf as one instruction
# (errno is never read). Results stay within the stated float tolerances.
target_compile_options(hycol_fw_model PRIVATE -ffp-contract=fast -fno-math-errno)
# libm (the host's, or newlib's in a cross build) after the library on every
# link line; the sanitizers only on the host.
target_link_libraries(hycol_fw_model PUBLIC m)
if(NOT CMAKE_CROSSCOMPILING)
  target_link_libraries(hycol_fw_model PUBLIC hycol_sanitizers)
endif()

# The motor-driver CAN codecs of the gateway (MIT mode, moteus CAN FD).
add_subdirectory(can)

# The gateway loop between the controller, the driver codecs and the model.
add_subdirectory(loop)
