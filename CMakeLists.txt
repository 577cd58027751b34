cmake_minimum_required(VERSION 3.25)
project(ahc_hils VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

add_compile_options(-Wall -Wextra)
# scripts/setup.sh (and so CI) builds with -Werror: a warning fails the build.
option(HILS_WERROR "Treat compiler warnings as errors" OFF)
if(HILS_WERROR)
  add_compile_options(-Werror)
endif()

# Sanitizer and fuzzing builds (docs/reliability.md, "Fuzzing"): scripts/test.sh builds build-san/
# with both. HILS_SANITIZE: every target with ASan (LeakSanitizer included) and UBSan, aborting at
# the first finding. HILS_FUZZ (clang only, implies HILS_SANITIZE): the libraries also carry
# libFuzzer's coverage instrumentation (-fsanitize=fuzzer-no-link) and fuzz/ builds one libFuzzer
# executable per target; the tests link the same libraries (the sanitizer runtimes provide the
# coverage hooks), so one build dir serves both.
option(HILS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HILS_FUZZ "Build the libFuzzer targets in fuzz/ (clang; implies HILS_SANITIZE)" OFF)
if(HILS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "HILS_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  set(HILS_SANITIZE ON CACHE BOOL "" FORCE)
endif()
if(HILS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
  if(HILS_FUZZ)
    add_compile_options(-fsanitize=fuzzer-no-link)
  endif()
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MODBUS REQUIRED IMPORTED_TARGET libmodbus)

# Absolute source root, so tests and tools find config/ and ../shared.
add_compile_definitions(HILS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# Where web/ (hils_web) bundles the live web view that `hils gateway --http` serves.
add_compile_definitions(HILS_WEB_ROOT="${CMAKE_BINARY_DIR}/web")

include(cmake/HilsTest.cmake)
include(cmake/NodeToolchain.cmake)

add_subdirectory(modbus)  # before config: the register vocabulary everything else uses
add_subdirectory(config)
add_subdirectory(sim)
add_subdirectory(gateway)
add_subdirectory(plc_emulator)
add_subdirectory(runner)
add_subdirectory(sweep)
add_subdirectory(apps)
add_subdirectory(web web-cmake)  # binary dir != build/web, which vite empties

option(HILS_BUILD_TESTS "Build tests" ON)
if(HILS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(HILS_FUZZ)
  add_subdirectory(fuzz)
endif()
option(HILS_BUILD_BENCH "Build benchmarks" ON)
if(HILS_BUILD_BENCH)
  add_subdirectory(bench)
endif()
