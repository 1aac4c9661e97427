# The converged CPU reference (engine/ref): known answers on the CPU alone, and the GPU at its
# highest quality against it on every sample material and mode (lavapipe).
if(TARGET nacre_ref)
  # The converged references as committed data (tests/support/ref_store.h): the key starts with a
  # hash of the code a reference depends on, remade whenever one of these files changes.
  file(GLOB_RECURSE NACRE_REF_CODE CONFIGURE_DEPENDS
    ${PROJECT_SOURCE_DIR}/engine/ref/*.c ${PROJECT_SOURCE_DIR}/engine/ref/*.h
    ${PROJECT_SOURCE_DIR}/engine/params/params.c ${PROJECT_SOURCE_DIR}/engine/params/params.h
    ${PROJECT_SOURCE_DIR}/engine/params/camera.c ${PROJECT_SOURCE_DIR}/engine/util/util.c
    ${PROJECT_SOURCE_DIR}/engine/io/image_read.cpp ${PROJECT_SOURCE_DIR}/engine/io/image_io.cpp
    ${PROJECT_SOURCE_DIR}/engine/image/image_env.c ${PROJECT_SOURCE_DIR}/engine/image/image_env_spec.c
    ${PROJECT_SOURCE_DIR}/shaders/include/nacre/limits.h
    ${PROJECT_SOURCE_DIR}/engine/include/nacre/ref.h ${PROJECT_SOURCE_DIR}/shaders/shared.h
    ${PROJECT_SOURCE_DIR}/shaders/poisson.h ${PROJECT_SOURCE_DIR}/shaders/include/nacre/material_keys.def
    ${PROJECT_SOURCE_DIR}/engine/material/optics.c)
  list(SORT NACRE_REF_CODE)
  set(NACRE_REF_HASH_H ${CMAKE_CURRENT_BINARY_DIR}/ref_code/ref_code_hash.h)
  add_custom_command(OUTPUT ${NACRE_REF_HASH_H}
    COMMAND ${CMAKE_COMMAND} -DOUT=${NACRE_REF_HASH_H} "-DFILES=${NACRE_REF_CODE}"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/ref_code_hash.cmake
    DEPENDS ${NACRE_REF_CODE} ${CMAKE_CURRENT_SOURCE_DIR}/ref_code_hash.cmake
    COMMENT "Hashing the reference's code for tests/data/ref" VERBATIM)
  add_library(nacre_test_ref STATIC support/ref_store.c ${NACRE_REF_HASH_H})
  target_include_directories(nacre_test_ref PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/ref_code)
  target_link_libraries(nacre_test_ref PUBLIC nacre_test_render nacre_ref)
  target_compile_options(nacre_test_ref PRIVATE ${NACRE_WARNINGS})

  nacre_add_test(NAME test_ref_known SOURCES test_ref_known.c CPU)
  target_link_libraries(test_ref_known PRIVATE nacre_ref)
  target_include_directories(test_ref_known PRIVATE ${PROJECT_SOURCE_DIR}/engine/ref ${PROJECT_SOURCE_DIR}/shaders)

  # One ctest test per sample material and lighting mode (-p picks its cases), so -j spreads
  # them; the references come from tests/data/ref.
  add_executable(test_ref_gpu test_ref_gpu.c)
  target_link_libraries(test_ref_gpu PRIVATE nacre_test_ref nacre_testlib)
  target_compile_options(test_ref_gpu PRIVATE ${NACRE_WARNINGS})
  file(GLOB NACRE_SAMPLE_MATERIALS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/materials/*.json)
  set(stems optics_checker)
  foreach(m ${NACRE_SAMPLE_MATERIALS})
    get_filename_component(stem ${m} NAME_WE)
    list(APPEND stems ${stem})
  endforeach()
  foreach(stem ${stems})
    foreach(mode lightmap normal-taps blurred-normal)
      set(name test_ref_gpu_${stem}_${mode})
      add_test(NAME ${name} COMMAND test_ref_gpu -p ${stem}/${mode} -p ${stem}+interreflection/${mode}
               WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
      set_tests_properties(${name} PROPERTIES ENVIRONMENT "${NACRE_TEST_ENV}" SKIP_RETURN_CODE 77 LABELS "gpu;ref")
    endforeach()
  endforeach()
  # Every case of the suite lies in exactly one of the tests above.
  add_test(NAME test_ref_gpu_split COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_ref_split.sh
           $<TARGET_FILE:test_ref_gpu> ${stems} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(test_ref_gpu_split PROPERTIES ENVIRONMENT "${NACRE_TEST_ENV}" LABELS "unit")

  # The Gaussian propagation's cap against the reference; --measure: docs/performance.md's
  # "Separable propagation" table (the bench's error metric, fetch model and median).
  nacre_add_test(NAME test_prop_cost SOURCES test_prop_cost.c ${PROJECT_SOURCE_DIR}/tools/bench/metrics.c ${PROJECT_SOURCE_DIR}/tools/bench/ciede2000.c
    ${PROJECT_SOURCE_DIR}/tools/bench/fetches.c ${PROJECT_SOURCE_DIR}/tools/bench/util.c)
  target_link_libraries(test_prop_cost PRIVATE nacre_test_ref)
  target_include_directories(test_prop_cost PRIVATE ${PROJECT_SOURCE_DIR}/tools)

  # base_blur "pyramid": the levels, the GPU's reads against the exact Gaussian on a stretched
  # plane, leave-out, extremes; --measure: docs/technique.md 5.2's table.
  # Under the sanitizers a reference it must compute (ref_store.h) takes tens of times longer:
  # --quick, the stretch table's pyramid column at two stretches (the same bounds).
  set(MAP_PYRAMID_ARGS "")
  if(NACRE_SANITIZE)
    set(MAP_PYRAMID_ARGS --quick)
  endif()
  nacre_add_test(NAME test_map_pyramid SOURCES test_map_pyramid.c ARGS ${MAP_PYRAMID_ARGS})
  target_link_libraries(test_map_pyramid PRIVATE nacre_test_ref nacre_image)

  # Interreflection: closed-form adding equations and 64-layer stability, GPU and reference.
  nacre_add_test(NAME test_interrefl SOURCES test_interrefl.c)
  target_link_libraries(test_interrefl PRIVATE nacre_test_render nacre_ref)
  # The interface's closure 1 / (n^2 (1 - r_i R)) (material "fresnel") against the optics
  # module, GPU and reference.
  nacre_add_test(NAME test_interface SOURCES test_interface.c)
  target_link_libraries(test_interface PRIVATE nacre_test_render nacre_ref)
  # The light blur in the image: 10-90% knife-edge widths per channel, GPU against reference.
  nacre_add_test(NAME test_blur_law SOURCES test_blur_law.c)
  target_link_libraries(test_blur_law PRIVATE nacre_test_render nacre_ref)

  # The outer surface's glTF terms (GGX, emission, base_factor): closed forms on the GPU and in
  # the reference, glossy black plastic's highlight, leave-out.
  nacre_add_test(NAME test_pbr SOURCES test_pbr.c)
  target_link_libraries(test_pbr PRIVATE nacre_test_render nacre_ref)

  # glTF's COLOR_0 times the base (material "vertex_color"): both paths against the reference,
  # leave-out (white vertices bit-identical, no G-buffer target), tests/data/geo/color.gltf in a scene.
  nacre_add_test(NAME test_vertex_color SOURCES test_vertex_color.c)
  target_link_libraries(test_vertex_color PRIVATE nacre_test_render nacre_ref)

  # Per-layer sampler modes (wrap_u, wrap_v, filter, minify; glTF's samplers): the reference's
  # reads, the GPU against it in each mode on both paths, leave-out, the glTF fallback's modes.
  nacre_add_test(NAME test_sampler_modes SOURCES test_sampler_modes.c)
  target_link_libraries(test_sampler_modes PRIVATE nacre_test_render nacre_ref nacre_scene)
  target_include_directories(test_sampler_modes PRIVATE ${PROJECT_SOURCE_DIR}/engine/ref)
endif()
