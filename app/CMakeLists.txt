# The one command-line program: render with any caster or model, compare, inspect.
# Each caster/model contributes app/<name>_cmd.cpp defining register_<name>()
# and the library it needs; present files are picked up here.
set(VRW_APP_SOURCES vrw.cpp options.cpp)
set(VRW_APP_LIBS vrw_reference)
set(VRW_REGISTRARS "")
foreach(cmd vfray object_order hybrid cube3)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${cmd}_cmd.cpp AND TARGET vrw_${cmd})
    list(APPEND VRW_APP_SOURCES ${cmd}_cmd.cpp)
    list(APPEND VRW_APP_LIBS vrw_${cmd})
    string(APPEND VRW_REGISTRARS "vrw::cli::register_${cmd},")
  endif()
endforeach()
add_executable(vrw ${VRW_APP_SOURCES})
target_include_directories(vrw PRIVATE ${CLI11_INCLUDE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vrw PRIVATE ${VRW_APP_LIBS})
# An empty list still needs one element for the initializer list in main.
target_compile_definitions(vrw PRIVATE "VRW_REGISTRARS=${VRW_REGISTRARS}vrw::cli::register_none")
set_target_properties(vrw PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
