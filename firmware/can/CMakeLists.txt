# Motor-driver CAN codecs of the gateway (C11, freestanding, no heap): MIT
# mode (mini-cheetah / CubeMars AK) and the moteus CAN-FD register protocol.
# Built for the host (tests/host/test_can_codecs.cpp) and, unchanged, by the
# Cortex-M presets.
add_library(hycol_fw_can STATIC src/mit.c src/moteus.c src/slcan.c)
target_include_directories(hycol_fw_can PUBLIC include)
set_target_properties(hycol_fw_can PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(hycol_fw_can PRIVATE -pedantic -Wall -Wextra -Wconversion -Wdouble-promotion -Werror)
# Unlike hycol_fw_model, no -ffp-contract=fast: the wire codes are truncated
# or rounded float results, and host and target must produce the same bytes
# (ISO C mode keeps contraction off). No libm either: nothing to link.
if(NOT CMAKE_CROSSCOMPILING)
  target_link_libraries(hycol_fw_can PUBLIC hycol_sanitizers)
endif()
