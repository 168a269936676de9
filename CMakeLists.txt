cmake_minimum_required(VERSION 3.25)
project(manta VERSION 0.1.0 LANGUAGES CXX)

# manta: geometry -> captive tests (cfd) -> fits and coefficient database (coefficients)
# -> equations of motion (eom) -> maneuvers and stability (maneuvers) -> CLI (app).
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The static libraries are linked into the Python extension module too.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MANTA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MANTA_BUILD_TESTS "Build the tests" ON)
option(MANTA_BUILD_BENCH "Build the benchmarks" ON)
# The panel method's dense LU factorisation runs about twice as fast with the host's vector
# instructions (AVX2/FMA); the build and the runs happen on the same machine.
option(MANTA_NATIVE "Compile for the host CPU (-march=native)" ON)

add_compile_options(-Wall -Wextra)
if(MANTA_NATIVE)
  # GCC 12 reports false -Wmaybe-uninitialized warnings inside Eigen's AVX/AVX-512 kernels.
  add_compile_options(-march=native -Wno-maybe-uninitialized)
endif()
option(MANTA_FUZZ "Build the libFuzzer targets (fuzz/; clang only)" OFF)
if(MANTA_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MANTA_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++): libFuzzer is clang's")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(MANTA_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(Ceres 2.1 REQUIRED)  # coefficient fits (with SuiteSparse for large joint fits)
find_package(OpenMP REQUIRED)  # parallel influence-matrix assembly and Eigen's blocked LU
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
pkg_check_modules(SQLITE3 REQUIRED IMPORTED_TARGET sqlite3)  # the coefficient database

# The panel method's dense LU: OpenBLAS's LAPACK, linked by its own name (Debian's libopenblas-dev,
# pthread build) rather than through the liblapack.so.3 alternative, which may be a generic
# reference or ATLAS build several times slower.
find_library(MANTA_OPENBLAS_LIB NAMES openblas PATHS /usr/lib/x86_64-linux-gnu/openblas-pthread
  /usr/lib/x86_64-linux-gnu NO_DEFAULT_PATH REQUIRED)
message(STATUS "manta: dense LU from ${MANTA_OPENBLAS_LIB}")

# SUNDIALS: link the shared CVODE libraries directly (Debian's CMake package config
# references Fortran modules and static archives that may not be installed).
find_path(SUNDIALS_INCLUDE_DIR cvodes/cvodes.h REQUIRED)
find_library(SUNDIALS_CVODES_LIB sundials_cvodes REQUIRED)  # CVODES: CVODE with quadratures
find_library(SUNDIALS_NVECSERIAL_LIB sundials_nvecserial REQUIRED)
find_library(SUNDIALS_SUNLINSOLDENSE_LIB sundials_sunlinsoldense REQUIRED)
find_library(SUNDIALS_SUNMATRIXDENSE_LIB sundials_sunmatrixdense REQUIRED)
find_library(SUNDIALS_SUNNONLINSOLFP_LIB sundials_sunnonlinsolfixedpoint REQUIRED)
add_library(manta_sundials INTERFACE)
target_include_directories(manta_sundials SYSTEM INTERFACE ${SUNDIALS_INCLUDE_DIR})
target_link_libraries(manta_sundials INTERFACE ${SUNDIALS_CVODES_LIB} ${SUNDIALS_NVECSERIAL_LIB}
  ${SUNDIALS_SUNLINSOLDENSE_LIB} ${SUNDIALS_SUNMATRIXDENSE_LIB} ${SUNDIALS_SUNNONLINSOLFP_LIB})

add_subdirectory(common)
add_subdirectory(cfd)
add_subdirectory(coefficients)
add_subdirectory(eom)
add_subdirectory(maneuvers)
add_subdirectory(pipeline)
add_subdirectory(app)
add_subdirectory(python)

add_subdirectory(fuzz)
if(MANTA_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(MANTA_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
