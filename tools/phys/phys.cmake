# nacre phys (issue 13): the physical reference through Blender's Cycles, and nacre fit, which
# fits a material to it. Blender is needed only
# at run time (tools/setup.sh installs it); the command says so clearly where it is missing.
# The physical reference (tools/phys/) and the fit (tools/fit/) are libraries; tools/cli/cli_phys.c
# and cli_fit.c the commands over them.
add_library(nacre_phys STATIC phys/scene.c phys/hash.c phys/cache.c phys/blender.c phys/fail.c phys/reference.c
  phys/medium.c phys/offset.c phys/filter.c phys/ground.c)
target_include_directories(nacre_phys PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/phys)
target_link_libraries(nacre_phys PUBLIC nacre_core m)
target_compile_options(nacre_phys PRIVATE ${NACRE_WARNINGS})
add_library(nacre_fit STATIC fit/free.c fit/simplex.c fit/eval.c)
target_include_directories(nacre_fit PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/fit)
target_link_libraries(nacre_fit PUBLIC nacre_phys nacre m)
target_compile_options(nacre_fit PRIVATE ${NACRE_WARNINGS})
target_sources(nacre_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_phys.c ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_fit.c
  ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_unwrap.c)
# nacre unwrap (issue 21's second path): Blender's Smart UV Project written as TEXCOORD_1.
set_property(SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_unwrap.c APPEND PROPERTY COMPILE_DEFINITIONS
  NACRE_UNWRAP_SCRIPT_SOURCE="${CMAKE_CURRENT_SOURCE_DIR}/unwrap/nacre_unwrap.py"
  NACRE_UNWRAP_SCRIPT_INSTALLED="${CMAKE_INSTALL_FULL_DATADIR}/nacre/unwrap/nacre_unwrap.py")
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/unwrap/nacre_unwrap.py DESTINATION ${CMAKE_INSTALL_DATADIR}/nacre/unwrap)
target_link_libraries(nacre_cli PRIVATE nacre_fit nacre_phys)
# Whatever links the physical reference may use it: the commands, and the bench's --phys
# (tools/bench/physical.c, in nacre_bench).
target_compile_definitions(nacre_phys INTERFACE NACRE_HAVE_PHYS)
target_compile_definitions(nacre_phys PRIVATE
  NACRE_PHYS_SCRIPT_SOURCE="${CMAKE_CURRENT_SOURCE_DIR}/phys/nacre_phys.py"
  NACRE_PHYS_SCRIPT_INSTALLED="${CMAKE_INSTALL_FULL_DATADIR}/nacre/phys/nacre_phys.py")
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/phys/nacre_phys.py DESTINATION ${CMAKE_INSTALL_DATADIR}/nacre/phys)
# The model-change measurements' image comparison (docs/physics.md, "Model changes measured").
add_executable(phys_diff ${CMAKE_CURRENT_SOURCE_DIR}/phys/phys_diff.c)
target_link_libraries(phys_diff PRIVATE nacre_io m)
target_include_directories(phys_diff PRIVATE ${PROJECT_SOURCE_DIR}/engine/io)
target_compile_options(phys_diff PRIVATE ${NACRE_WARNINGS})
