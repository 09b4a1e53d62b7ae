# The one command-line program: render with any caster, compare, inspect.
add_executable(vrw vrw.cpp options.cpp)
target_include_directories(vrw PRIVATE ${CLI11_INCLUDE_DIR})
target_link_libraries(vrw PRIVATE vrw_reference)
set_target_properties(vrw PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
