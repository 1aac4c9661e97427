# GPU tests of the renderer on lavapipe (validation on): known answers, resources left out,
# grazing views, fragment vs compute, every sample material, golden images, supersampling.
set(NACRE_RENDER_TESTS known leftout grazing samples paths golden scene drift knife reload budget dilate aa env stage shadow scale threads
  envspec envcost envao)
foreach(t ${NACRE_RENDER_TESTS})
  nacre_add_test(NAME test_render_${t} SOURCES test_render_${t}.c)
  target_link_libraries(test_render_${t} PRIVATE nacre_test_render)
  # poisson.h: the tap tables the shaders use, shared with the CPU references.
  target_include_directories(test_render_${t} PRIVATE ${PROJECT_SOURCE_DIR}/shaders)
endforeach()
# The environment against the CPU reference, where it is built.
if(TARGET nacre_ref)
  foreach(t env envspec envao)
    target_link_libraries(test_render_${t} PRIVATE nacre_ref)
    target_compile_definitions(test_render_${t} PRIVATE NACRE_HAVE_REF=1)
  endforeach()
endif()
# The viewer's loop timed (docs/performance.md): the staged build of the heart's light maps runs
# to completion under validation; the timings are its printed figures, never asserted.
nacre_add_test(NAME test_stage_loop SOURCES stage_loop.c ARGS --steps 2 --size 48x32 materials/heart.json)
# The pipeline cache on disk: a warm cache makes the same picture; damaged files are ignored.
nacre_add_test(NAME test_pipeline_cache SOURCES test_pipeline_cache.c)
target_link_libraries(test_pipeline_cache PRIVATE nacre_test_render)
