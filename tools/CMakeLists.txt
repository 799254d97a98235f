# Each tool is a thin main.cpp over the library.
function(gf_tool name)
  add_executable(${name} ${name}/main.cpp)
  target_link_libraries(${name} PRIVATE gestalt_forest)
  install(TARGETS ${name} RUNTIME DESTINATION bin)
endfunction()

gf_tool(ppm-place)
