# The one command-line program: render with any caster or model, compare, inspect.
# Commands register themselves (app/registry.h): the golden casters' commands are the
# *_cmd.cpp files here, each linking the caster library of its name (vrw_<name>); every model
# adds its own cmd.cpp and library from its folder (vrw_add_model, cmake/VrwKit.cmake).
file(GLOB VRW_CASTER_COMMANDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_cmd.cpp)
add_executable(vrw vrw.cpp options.cpp registry.cpp model_cli.cpp sc_main_stub.cpp)
target_include_directories(vrw PRIVATE ${CLI11_INCLUDE_DIR})
target_link_libraries(vrw PRIVATE vrw_reference vrw_bench_common)
foreach(f ${VRW_CASTER_COMMANDS})
  get_filename_component(name ${f} NAME_WE)
  string(REGEX REPLACE "_cmd$" "" caster ${name})
  if(TARGET vrw_${caster})
    target_sources(vrw PRIVATE ${f})
    target_link_libraries(vrw PRIVATE vrw_${caster})
  endif()
endforeach()
set_target_properties(vrw PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
