# The CLI: argument parsing and output only; everything else goes through the public API.
add_executable(nacre_cli nacre.c cli_common.c cli_render.c cli_check.c)
set_target_properties(nacre_cli PROPERTIES OUTPUT_NAME nacre RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(nacre_cli PRIVATE nacre m)
target_compile_options(nacre_cli PRIVATE ${NACRE_WARNINGS})
target_compile_definitions(nacre_cli PRIVATE NACRE_VERSION="${PROJECT_VERSION}")
install(TARGETS nacre_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Further commands, each in its own fragment that adds its sources to nacre_cli and defines
# NACRE_HAVE_<COMMAND> for the dispatcher in nacre.c.
include(${CMAKE_CURRENT_SOURCE_DIR}/ref_bench.cmake OPTIONAL)  # nacre ref, nacre bench
include(${CMAKE_CURRENT_SOURCE_DIR}/view.cmake OPTIONAL)       # nacre view

include(${CMAKE_CURRENT_SOURCE_DIR}/gen_fixture.cmake OPTIONAL)

# Procedural, reproducible texture generator for the sample materials (materials/textures/).
include(${CMAKE_CURRENT_SOURCE_DIR}/gentex/gentex.cmake OPTIONAL)
