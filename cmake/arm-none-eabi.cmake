# CMake toolchain file: bare-metal Arm (Cortex-M) with Debian's
# gcc-arm-none-eabi + libnewlib-arm-none-eabi. The CPU flags (-mcpu, -mfpu,
# -mfloat-abi) come from the configure presets (CMakePresets.json:
# cortex-m4f, cortex-m3) through CMAKE_C_FLAGS, so one toolchain file serves
# both cores; gcc picks the matching newlib multilib from them.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)

set(HYCOL_ARM_TRIPLE arm-none-eabi)
find_program(CMAKE_C_COMPILER ${HYCOL_ARM_TRIPLE}-gcc REQUIRED)
find_program(CMAKE_CXX_COMPILER ${HYCOL_ARM_TRIPLE}-g++ REQUIRED)
set(CMAKE_ASM_COMPILER "${CMAKE_C_COMPILER}")
find_program(CMAKE_OBJCOPY ${HYCOL_ARM_TRIPLE}-objcopy REQUIRED)
find_program(CMAKE_OBJDUMP ${HYCOL_ARM_TRIPLE}-objdump REQUIRED)
find_program(CMAKE_SIZE ${HYCOL_ARM_TRIPLE}-size REQUIRED)
find_program(CMAKE_NM ${HYCOL_ARM_TRIPLE}-nm REQUIRED)

# No hosted executables can be linked without a board's startup and linker
# script: compiler checks build a static library instead.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

# Nothing from the host: headers, libraries and packages only from the
# cross toolchain's own sysroot (programs such as qemu still from the host).
execute_process(COMMAND "${CMAKE_C_COMPILER}" -print-sysroot
  OUTPUT_VARIABLE _hycol_arm_sysroot OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT _hycol_arm_sysroot)
  get_filename_component(_hycol_arm_bin "${CMAKE_C_COMPILER}" DIRECTORY)
  get_filename_component(_hycol_arm_sysroot "${_hycol_arm_bin}/../lib/${HYCOL_ARM_TRIPLE}" ABSOLUTE)
endif()
set(CMAKE_FIND_ROOT_PATH "${_hycol_arm_sysroot}")
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
set(CMAKE_SYSTEM_PREFIX_PATH "")
set(CMAKE_SYSTEM_INCLUDE_PATH "")
set(CMAKE_SYSTEM_LIBRARY_PATH "")
