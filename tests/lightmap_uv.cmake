# Light maps on any UV layout: light-map mode against normal-taps on the lm_*.gltf fixtures and
# (with --assets, skipped when ../shared/assets is absent) on every shared glTF.
nacre_add_test(NAME test_lightmap_uv SOURCES test_lightmap_uv.c)
nacre_add_test(NAME test_lightmap_uv_assets SOURCES test_lightmap_uv.c ARGS --assets)
foreach(t test_lightmap_uv test_lightmap_uv_assets)
  target_link_libraries(${t} PRIVATE nacre_test_render)
endforeach()
# The UV analysis on the CPU (engine/mesh/mesh_uv.c, uv_atlas.c), and the reference's refusal.
nacre_add_test(NAME test_lightmap_uv_analysis SOURCES test_lightmap_uv_analysis.c CPU)
if(TARGET nacre_ref)
  target_link_libraries(test_lightmap_uv_analysis PRIVATE nacre_ref)
  target_compile_definitions(test_lightmap_uv_analysis PRIVATE NACRE_TEST_REF=1)
endif()
