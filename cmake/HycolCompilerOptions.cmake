# Warning flags and sanitizer switch shared by every host target.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)

set(HYCOL_SANITIZE "" CACHE STRING "Sanitizers for host targets, e.g. address,undefined")

add_library(hycol_warnings INTERFACE)
target_compile_options(hycol_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast
  -Wcast-align -Woverloaded-virtual -Wnull-dereference)

add_library(hycol_sanitizers INTERFACE)
if(HYCOL_SANITIZE)
  target_compile_options(hycol_sanitizers INTERFACE
    -fsanitize=${HYCOL_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(hycol_sanitizers INTERFACE -fsanitize=${HYCOL_SANITIZE})
endif()
