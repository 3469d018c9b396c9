# Every host dependency comes from a Debian 12 package; nothing is vendored.
# The package names are kept in one list, `run` (deps_host), so that setup and
# this file agree.
find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)          # libeigen3-dev
find_package(fcl 0.7 REQUIRED)                       # libfcl-dev (+ libccd-dev)
find_package(assimp REQUIRED)                        # libassimp-dev
find_package(yaml-cpp REQUIRED)                      # libyaml-cpp-dev
find_package(nlohmann_json 3.10 REQUIRED)            # nlohmann-json3-dev
find_package(CLI11 REQUIRED)                         # libcli11-dev
find_package(NLopt 2.7 REQUIRED)                     # libnlopt-cxx-dev (capsule fitting)
find_package(Qhull REQUIRED)                         # libqhull-dev (convex hull volumes)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)      # liburdfdom-dev
pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET tinyxml)      # libtinyxml-dev (URDF/SRDF XML)
find_package(nanoflann REQUIRED)                     # libnanoflann-dev (exact d_S: k-d tree)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)          # libfftw3-dev (Fourier baseline)
find_package(PNG REQUIRED)                           # libpng-dev (d_S pictures)
# libsvm-dev ships neither a CMake config nor a .pc file.
find_path(LIBSVM_INCLUDE_DIR svm.h PATH_SUFFIXES libsvm REQUIRED)
find_library(LIBSVM_LIBRARY svm REQUIRED)
add_library(hycol_libsvm INTERFACE)
target_include_directories(hycol_libsvm SYSTEM INTERFACE ${LIBSVM_INCLUDE_DIR})
target_link_libraries(hycol_libsvm INTERFACE ${LIBSVM_LIBRARY})
find_package(Threads REQUIRED)
if(HYCOL_BUILD_TESTS)
  find_package(GTest REQUIRED)                       # libgtest-dev, libgmock-dev
endif()
if(HYCOL_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)                   # libbenchmark-dev
endif()
