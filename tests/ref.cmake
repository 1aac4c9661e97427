# The converged CPU reference (engine/ref): known answers on the CPU alone, and the GPU at its
# highest quality against it on every sample material and mode (lavapipe).
if(TARGET nacre_ref)
  nacre_add_test(NAME test_ref_known SOURCES test_ref_known.c CPU)
  target_link_libraries(test_ref_known PRIVATE nacre_ref)
  target_include_directories(test_ref_known PRIVATE ${PROJECT_SOURCE_DIR}/engine/ref ${PROJECT_SOURCE_DIR}/shaders)

  nacre_add_test(NAME test_ref_gpu SOURCES test_ref_gpu.c)
  target_link_libraries(test_ref_gpu PRIVATE nacre_test_render nacre_ref)
  # Warnings are errors here even in a build that turns NACRE_WERROR off.
  target_compile_options(test_ref_gpu PRIVATE -Wall -Wextra -Werror)

  # The Gaussian propagation's cap against the reference; --measure: docs/performance.md's
  # "Separable propagation" table (the bench's error metric, fetch model and median).
  nacre_add_test(NAME test_prop_cost SOURCES test_prop_cost.c ${PROJECT_SOURCE_DIR}/tools/bench/metrics.c
    ${PROJECT_SOURCE_DIR}/tools/bench/fetches.c ${PROJECT_SOURCE_DIR}/tools/bench/util.c)
  target_link_libraries(test_prop_cost PRIVATE nacre_test_render nacre_ref)
  target_include_directories(test_prop_cost PRIVATE ${PROJECT_SOURCE_DIR}/tools)

  # base_blur "pyramid": the levels, the GPU's reads against the exact Gaussian on a stretched
  # plane, leave-out, extremes; --measure: docs/technique.md 5.2's table.
  # Under the sanitizers its references take tens of times longer: --quick, the stretch table's
  # pyramid column at two stretches (the same bounds).
  set(MAP_PYRAMID_ARGS "")
  if(NACRE_SANITIZE)
    set(MAP_PYRAMID_ARGS --quick)
  endif()
  nacre_add_test(NAME test_map_pyramid SOURCES test_map_pyramid.c ARGS ${MAP_PYRAMID_ARGS})
  target_link_libraries(test_map_pyramid PRIVATE nacre_test_render nacre_ref)
  target_link_libraries(test_map_pyramid PRIVATE nacre_image)

  # Interreflection: closed-form adding equations and 64-layer stability, GPU and reference.
  nacre_add_test(NAME test_interrefl SOURCES test_interrefl.c)
  target_link_libraries(test_interrefl PRIVATE nacre_test_render nacre_ref)
endif()
