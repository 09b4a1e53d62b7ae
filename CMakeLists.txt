cmake_minimum_required(VERSION 3.20)
project(vrw VERSION 0.1 LANGUAGES C CXX)

# SystemC 2.3.4 on Debian is built as C++17; any other standard fails to link
# (sc_api_version_2_3_4_cxx201703L). Keep it exact.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(VRW_SANITIZE "Build with AddressSanitizer and UBSan (scripts/sanitize.sh)" OFF)
option(VRW_BENCHMARKS "Build the Google Benchmark programs" ON)
option(VRW_TESTS "Build the GoogleTest suite" ON)
option(VRW_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; scripts/fuzz.sh)" OFF)

# Every sanitizer report is an error: the first one stops the program (-fno-sanitize-recover).
# float-cast-overflow is not part of -fsanitize=undefined.
set(VRW_SANITIZERS -fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all)
if(VRW_SANITIZE OR VRW_FUZZ)
  add_compile_options(${VRW_SANITIZERS} -fno-omit-frame-pointer)
  add_link_options(${VRW_SANITIZERS})
endif()
if(VRW_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "VRW_FUZZ needs clang's libFuzzer: configure with CC=clang CXX=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link -g)  # coverage for libFuzzer; fuzz targets link -fsanitize=fuzzer
endif()
add_compile_options(-Wall -Wextra)
find_program(VRW_CCACHE ccache)
if(VRW_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${VRW_CCACHE})  # several build trees share one cache
endif()

find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)
# SystemC ships no CMake package; OpenImageIO's CMake config names a missing
# OpenCV include dir on Debian 12, so both come through pkg-config.
pkg_check_modules(SystemC REQUIRED IMPORTED_TARGET systemc)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
find_package(PNG REQUIRED)
# teem's CMake config points at its build machine's paths.
find_library(TEEM_LIBRARY teem REQUIRED)
find_path(TEEM_INCLUDE_DIR teem/nrrd.h REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 CONFIG QUIET)
find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)

# Where the shared real datasets live (read in place, never copied): beside
# the clone, else the workplace's shared folder.
get_filename_component(_vrw_data "${CMAKE_SOURCE_DIR}/../shared/data" ABSOLUTE)
if(NOT EXISTS "${_vrw_data}/README.md" AND EXISTS "/work/shared/data/README.md")
  set(_vrw_data "/work/shared/data")
endif()
set(VRW_DATA_DIR "${_vrw_data}" CACHE PATH "Directory of the shared real datasets")
message(STATUS "vrw: datasets from ${VRW_DATA_DIR}")

include(cmake/VrwKit.cmake)
if(VRW_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
endif()

# Order: the golden casters, the model kit (rtl_models/, tlm/, testbench/ common parts), the
# vrw program, then every model folder (each adds itself to vrw), benchmarks and tests.
add_subdirectory(reference)
add_subdirectory(testbench)
add_subdirectory(rtl_models)
add_subdirectory(tlm)
add_subdirectory(app)
file(GLOB VRW_MODEL_DIRS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/models/*/CMakeLists.txt)
# VRW_MODELS: build only these model folders (the sanitizer build in CI); empty: every model.
set(VRW_MODELS "" CACHE STRING "Model folders to build (e.g. cube3;passthrough); empty: all")
foreach(m ${VRW_MODEL_DIRS})
  get_filename_component(d ${m} DIRECTORY)
  get_filename_component(n ${d} NAME)
  if(VRW_MODELS AND NOT n IN_LIST VRW_MODELS)
    continue()
  endif()
  add_subdirectory(${d})
endforeach()
if(VRW_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(VRW_TESTS)
  add_subdirectory(tests)
endif()
if(VRW_TESTS OR VRW_FUZZ)
  add_subdirectory(tests/fuzz)  # fuzz targets (VRW_FUZZ) and the replay of their seeds and findings
endif()
if(VRW_TESTS)
  # unit-tests: every test binary of label unit (what scripts/sanitize.sh builds), without the rest.
  get_property(_vrw_unit GLOBAL PROPERTY VRW_TEST_TARGETS_unit)
  add_custom_target(unit-tests)
  add_dependencies(unit-tests ${_vrw_unit})
endif()
