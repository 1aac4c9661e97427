# The tools, one folder each: cli/ (the nacre command: argument parsing and output only;
# everything else goes through the public API), bench/ (nacre ref and nacre bench), view/ (nacre
# view), example/ (nacre-embed, an application embedding nacre), gentex/ (the sample textures'
# generator), fixture/ (the glTF test fixture's generator).
add_executable(nacre_cli cli/nacre.c cli/cli_common.c cli/cli_progress.c cli/cli_render.c cli/cli_animate.c cli/cli_check.c)
set_target_properties(nacre_cli PROPERTIES OUTPUT_NAME nacre RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_include_directories(nacre_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(nacre_cli PRIVATE nacre m Threads::Threads)
target_compile_options(nacre_cli PRIVATE ${NACRE_WARNINGS})
target_compile_definitions(nacre_cli PRIVATE NACRE_VERSION="${PROJECT_VERSION}")
install(TARGETS nacre_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Further commands, each in its own fragment that adds its sources to nacre_cli and defines
# NACRE_HAVE_<COMMAND> for the dispatcher in cli/nacre.c.
include(${CMAKE_CURRENT_SOURCE_DIR}/bench/bench.cmake OPTIONAL)  # nacre ref, nacre bench
include(${CMAKE_CURRENT_SOURCE_DIR}/view/view.cmake OPTIONAL)    # nacre view
include(${CMAKE_CURRENT_SOURCE_DIR}/phys/phys.cmake OPTIONAL)    # nacre phys: the physical reference (Blender Cycles)
include(${CMAKE_CURRENT_SOURCE_DIR}/example/example.cmake OPTIONAL)  # nacre-embed: nacre in an application's frame
include(${CMAKE_CURRENT_SOURCE_DIR}/lookdev/lookdev.cmake OPTIONAL)  # nacre-tile: the look-dev pictures' montage

include(${CMAKE_CURRENT_SOURCE_DIR}/fixture/fixture.cmake OPTIONAL)

# Procedural, reproducible texture generator for the sample materials (materials/textures/).
include(${CMAKE_CURRENT_SOURCE_DIR}/gentex/gentex.cmake OPTIONAL)

if(NACRE_BUILD_TESTS)
  nacre_check_labels(${CMAKE_CURRENT_SOURCE_DIR})   # tests/labels.cmake
endif()
