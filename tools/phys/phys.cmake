# nacre phys (issue 13): the physical reference through Blender's Cycles, and nacre fit, which
# fits a material to it. Blender is needed only
# at run time (tools/setup.sh installs it); the command says so clearly where it is missing.
target_sources(nacre_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_phys.c ${CMAKE_CURRENT_SOURCE_DIR}/phys/scene.c
  ${CMAKE_CURRENT_SOURCE_DIR}/phys/hash.c ${CMAKE_CURRENT_SOURCE_DIR}/phys/cache.c
  ${CMAKE_CURRENT_SOURCE_DIR}/phys/blender.c ${CMAKE_CURRENT_SOURCE_DIR}/phys/fail.c
  ${CMAKE_CURRENT_SOURCE_DIR}/phys/reference.c ${CMAKE_CURRENT_SOURCE_DIR}/phys/medium.c
  ${CMAKE_CURRENT_SOURCE_DIR}/phys/offset.c
  ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_fit.c ${CMAKE_CURRENT_SOURCE_DIR}/fit/free.c ${CMAKE_CURRENT_SOURCE_DIR}/fit/simplex.c)
target_compile_definitions(nacre_cli PRIVATE NACRE_HAVE_PHYS
  NACRE_PHYS_SCRIPT_SOURCE="${CMAKE_CURRENT_SOURCE_DIR}/phys/nacre_phys.py"
  NACRE_PHYS_SCRIPT_INSTALLED="${CMAKE_INSTALL_FULL_DATADIR}/nacre/phys/nacre_phys.py")
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/phys/nacre_phys.py DESTINATION ${CMAKE_INSTALL_DATADIR}/nacre/phys)
# The model-change measurements' image comparison (docs/physics.md, "Model changes measured").
add_executable(phys_diff ${CMAKE_CURRENT_SOURCE_DIR}/phys/phys_diff.c)
target_link_libraries(phys_diff PRIVATE nacre_io m)
target_include_directories(phys_diff PRIVATE ${PROJECT_SOURCE_DIR}/engine/io)
target_compile_options(phys_diff PRIVATE ${NACRE_WARNINGS})
