# Fuzz targets for the input parsers (libFuzzer; see tests/fuzz/README.md), and in every test
# build the replay of the committed seeds and findings (label unit).
#   fuzz_<name>.cpp     one target: LLVMFuzzerTestOneInput over one parser
#   seeds/<name>/       hand-written seeds (the bad-input tests' files, the issue's corpus)
#   regressions/<name>/ every input a fuzz run found, kept after its fix
# -DVRW_FUZZ=ON (clang): fuzz_<name> binaries, fuzz_make_seeds (the corpus from the real data).
set(VRW_FUZZ_NAMES nrrd_attached nrrd_detached raw_layout off vtk tf_json)
set(_fuzz_libs_off vrw_vfray)
set(_fuzz_libs_vtk vrw_vfray)

function(_vrw_fuzz_sources name out)
  set(srcs ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${name}.cpp)
  if(name STREQUAL "raw_layout")
    list(APPEND srcs ${PROJECT_SOURCE_DIR}/app/options.cpp)  # vrw's own volume options
  endif()
  set(${out} ${srcs} PARENT_SCOPE)
endfunction()

function(_vrw_fuzz_link target name)
  target_link_libraries(${target} PRIVATE vrw_reference ${_fuzz_libs_${name}})
  target_include_directories(${target} PRIVATE ${CLI11_INCLUDE_DIR})
endfunction()

if(VRW_FUZZ)
  add_custom_target(fuzz)
  foreach(n ${VRW_FUZZ_NAMES})
    _vrw_fuzz_sources(${n} srcs)
    add_executable(fuzz_${n} ${srcs})
    _vrw_fuzz_link(fuzz_${n} ${n})
    target_link_options(fuzz_${n} PRIVATE -fsanitize=fuzzer)
    add_dependencies(fuzz fuzz_${n})
  endforeach()
  add_executable(fuzz_make_seeds make_seeds.cpp)
  target_link_libraries(fuzz_make_seeds PRIVATE ZLIB::ZLIB)
  add_dependencies(fuzz fuzz_make_seeds)
endif()

if(VRW_TESTS)
  foreach(n ${VRW_FUZZ_NAMES})
    _vrw_fuzz_sources(${n} srcs)
    add_executable(fuzz_replay_${n} ${srcs} replay_main.cpp)
    _vrw_fuzz_link(fuzz_replay_${n} ${n})
    set(dirs ${CMAKE_CURRENT_SOURCE_DIR}/seeds/${n})
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${n})
      list(APPEND dirs --refused ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${n})
    endif()
    add_test(NAME FuzzReplay.${n} COMMAND fuzz_replay_${n} ${dirs})
    set_tests_properties(FuzzReplay.${n} PROPERTIES LABELS unit TIMEOUT ${VRW_TIMEOUT_unit})
    set_property(GLOBAL APPEND PROPERTY VRW_TEST_TARGETS_unit fuzz_replay_${n})
  endforeach()
endif()
