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

option(VRW_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(VRW_BENCHMARKS "Build the Google Benchmark programs" ON)
option(VRW_TESTS "Build the GoogleTest suite" ON)

if(VRW_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
add_compile_options(-Wall -Wextra)

find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)
# SystemC ships no CMake package; OpenImageIO's CMake config names a missing
# OpenCV include dir on Debian 12, so both come through pkg-config.
pkg_check_modules(SystemC REQUIRED IMPORTED_TARGET systemc)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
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

add_subdirectory(reference)
# SystemC support first (it lives with the benches); then models, then the benches that use them.
add_library(vrw_sc_support testbench/common/sc_support.cpp)
target_include_directories(vrw_sc_support PUBLIC ${CMAKE_SOURCE_DIR}/testbench/common)
target_link_libraries(vrw_sc_support PUBLIC PkgConfig::SystemC vrw_reference)
add_subdirectory(tlm)
add_subdirectory(rtl_models)
add_subdirectory(testbench)
add_subdirectory(app)
if(VRW_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(VRW_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
