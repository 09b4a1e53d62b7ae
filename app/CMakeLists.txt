# The one command-line program: render with any caster or model, compare, inspect.
# Commands register themselves (app/registry.h): the golden casters' commands are the
# *_cmd.cpp files here, each linking the caster library of its name (vrw_<name>); every model
# adds its own cmd.cpp and library from its folder (vrw_add_model, cmake/VrwKit.cmake).
file(GLOB VRW_CASTER_COMMANDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_cmd.cpp)
add_executable(vrw vrw.cpp options.cpp registry.cpp model_cli.cpp sc_main_stub.cpp
  sweep.cpp report.cpp)  # vrw sweep, vrw report (issue 13)
target_include_directories(vrw PRIVATE ${CLI11_INCLUDE_DIR})
target_link_libraries(vrw PRIVATE vrw_reference vrw_bench_common)
foreach(f ${VRW_CASTER_COMMANDS})
  get_filename_component(name ${f} NAME_WE)
  string(REGEX REPLACE "_cmd$" "" caster ${name})
  if(TARGET vrw_${caster})
    target_sources(vrw PRIVATE ${f})
    if(caster STREQUAL "object_order")
      target_sources(vrw PRIVATE object_order_params.cpp)  # shared with the VIRIM model
    endif()
    target_link_libraries(vrw PRIVATE vrw_${caster})
  endif()
endforeach()
# Where the shared datasets are, for commands that default to one (vrw cell --table2).
target_compile_definitions(vrw PRIVATE VRW_DATA_DIR="${VRW_DATA_DIR}" VRW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")  # scripts/plot.py
set_target_properties(vrw PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
