# The tests that drive the nacre command line (built only with it): each a C test that runs it.
function(nacre_cli_test name)
  if(TARGET nacre_cli)
    nacre_add_test(NAME ${name} SOURCES ${name}.c)
    add_dependencies(${name} nacre_cli)
  endif()
endfunction()
# nacre phys: the physical reference through Blender's Cycles (tests/test_phys.c). The cases that
# need Blender skip (77) where it is not installed; the README's commands install it.
nacre_cli_test(test_phys)
# nacre phys --env: one bright spot lands in the same pixel in nacre, the reference and Cycles.
nacre_cli_test(test_phys_env)
# nacre fit against the physical reference (tests/test_fit.c); skips (77) without Blender too.
nacre_cli_test(test_fit)
# nacre fit's search and parameters, on the CPU (tests/test_fit_search.c).
nacre_add_test(NAME test_fit_search SOURCES test_fit_search.c CPU)
target_link_libraries(test_fit_search PRIVATE nacre_fit)
# The medium's command-line form (tests/test_phys_medium.c), on the CPU.
nacre_add_test(NAME test_phys_medium SOURCES test_phys_medium.c CPU)
target_link_libraries(test_phys_medium PRIVATE nacre_phys)
# nacre unwrap: Blender's light-map UV written as TEXCOORD_1 (tests/test_cli_unwrap.sh); skips
# (77) without Blender.
if(TARGET nacre_cli AND TARGET test_lightmap_uv)
  add_test(NAME cli_unwrap COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_unwrap.sh $<TARGET_FILE:nacre_cli>
           $<TARGET_FILE:test_lightmap_uv> WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli_unwrap PROPERTIES ENVIRONMENT "${NACRE_TEST_ENV}" SKIP_RETURN_CODE 77)
endif()
# nacre phys --truth: the continuous-medium ground truth (tests/test_phys_truth.c); the refusals
# run everywhere, the renders skip (77) without Blender.
nacre_cli_test(test_phys_truth)
# The knife-edge widths of a derived medium against Cycles' (tests/test_knife_cycles.c); skips
# (77) without Blender.
nacre_cli_test(test_knife_cycles)
# The slab's reflectance against the light's angle, nacre against Cycles and the closed form
# (tests/test_angle_cycles.c); skips (77) without Blender.
nacre_cli_test(test_angle_cycles)
# nacre phys --ground and --scene-out (tests/test_phys_ground.c): the floor and the sphere's
# shadow on it in nacre's scene (runs everywhere) and in Cycles (skips (77) without Blender).
nacre_cli_test(test_phys_ground)
