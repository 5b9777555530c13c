cmake_minimum_required(VERSION 3.25)
project(tamp VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(TAMP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TAMP_BUILD_TESTS "Build the test suite" ON)
option(TAMP_BUILD_BENCHMARKS "Build the Google Benchmark micro-benchmarks" ON)
option(TAMP_FUZZ "Build the libFuzzer targets (clang only)" OFF)
option(TAMP_LAMMPS_PLUGIN "Build pair_style tamp for LAMMPS (needs scripts/lammps_sdk.sh)" OFF)
option(TAMP_UNITY_LIB "Compile the library's sources in batches (faster builds; CI's sanitizer build)" OFF)

find_package(OpenMP REQUIRED)
find_package(fmt REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)

# Warnings are errors on our own sources only; third-party headers are included as system headers.
set(TAMP_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Werror)

# sqrt() never needs to set errno here; without this, every sqrt carries a branch to the libm call.
# (No -ffast-math: results must stay IEEE-exact and reproducible, and NaN checks must work.)
add_compile_options(-fno-math-errno)
# No fused multiply-adds behind the code's back: the batched kernels' copies for AVX2 and AVX-512
# must give the same bits as the baseline build and the scalar reference path.
add_compile_options(-ffp-contract=off)

if(TAMP_FUZZ)
  # Coverage instrumentation for every source the fuzzer reaches, plus ASan and UBSan.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

if(TAMP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

configure_file(src/core/version.hpp.in ${CMAKE_BINARY_DIR}/generated/tamp/version.hpp @ONLY)

file(GLOB_RECURSE TAMP_LIB_SOURCES CONFIGURE_DEPENDS src/*.cpp)
list(FILTER TAMP_LIB_SOURCES EXCLUDE REGEX ".*/src/cli/main\\.cpp$")

add_library(tamp_lib STATIC ${TAMP_LIB_SOURCES})
target_include_directories(tamp_lib PUBLIC src ${CMAKE_BINARY_DIR}/generated)
target_include_directories(tamp_lib SYSTEM PUBLIC ${CLI11_INCLUDE_DIR})
target_link_libraries(tamp_lib PUBLIC OpenMP::OpenMP_CXX fmt::fmt PkgConfig::TOMLPP)
target_compile_options(tamp_lib PRIVATE ${TAMP_WARNINGS})
# A unity build parses the shared headers once per batch instead of once per source: the sanitizer
# build's library compiles in 2/3 of the time. Not the default: the Release build keeps one
# translation unit per source so that its inlining (and so its speed) stays what was measured.
if(TAMP_UNITY_LIB)
  set_target_properties(tamp_lib PROPERTIES UNITY_BUILD ON)
endif()

add_executable(tamp src/cli/main.cpp)
target_link_libraries(tamp PRIVATE tamp_lib)
target_compile_options(tamp PRIVATE ${TAMP_WARNINGS})
# `tamp contact --plot` runs the plot script of this source tree.
target_compile_definitions(tamp PRIVATE TAMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

if(TAMP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TAMP_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(TAMP_FUZZ)
  add_subdirectory(fuzz)
endif()
if(TAMP_LAMMPS_PLUGIN)
  enable_testing()
  add_subdirectory(lammps)
endif()
