# Each tool is a thin main.cpp (and, for tools with subcommands, one file
# per subcommand) over the library.
function(gf_tool name)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE gestalt_forest)
  install(TARGETS ${name} RUNTIME DESTINATION bin)
endfunction()

gf_tool(ppm-place)
gf_tool(coverage-infer)
gf_tool(grow-trees)
gf_tool(gestalt-group)
gf_tool(abstract)
gf_tool(lod-chain)
